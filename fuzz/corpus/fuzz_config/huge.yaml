problem: {name: gaussian-arms, means: [0.1, 0.5, 0.9]}
arms: {type: random}
replicates: 1000000000000
