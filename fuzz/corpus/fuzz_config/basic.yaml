seed: 3
horizon: 100
replicates: 2
problem:
  name: gp-sample
  dim: 1
