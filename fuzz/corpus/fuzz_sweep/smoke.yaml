# The quick start of docs/sweeps.md: 2 variants x 2 seeds of a short bandit run (seconds).
command: bandit
base:
  horizon: 100
  replicates: 3
  policies: [eps-maxinfo, gp-ucb]
  arms: {count: 50}
vary:
  problem.noise_sd: [0.05, 0.2]
seeds: [0, 1]
resources: {cpus: 1, mem: 1G, time: "00:05:00"}
