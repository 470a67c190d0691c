# The built-in default of `maxinfo bandit`, spelled out: the theory's own setting.
# maxinfo bandit --config experiments/configs/bandit-gp-sample-rbf.yaml
seed: 0
horizon: 2000
replicates: 20
problem: {name: gp-sample, dim: 2, noise_sd: 0.1, kernel: rbf, lengthscale: 0.2, outputscale: 1.0}
arms: {type: random, count: 500}
model: {kernel: problem, noise_sd: problem}
policies: [eps-maxinfo, boltzmann-maxinfo, gp-ucb, gp-ts, eps-greedy, boltzmann, greedy]
