command: bandit
base: {horizon: 10}
vary: {problem.noise_sd: [0.1]}
seeds: [18446744073709551615, -1, 010, 0x10]
replicates: 3
