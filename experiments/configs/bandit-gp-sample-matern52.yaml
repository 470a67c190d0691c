# f drawn from a Matérn-5/2 GP prior (rougher than RBF; gamma_T grows polynomially).
# maxinfo bandit --config experiments/configs/bandit-gp-sample-matern52.yaml
horizon: 2000
replicates: 20
problem: {name: gp-sample, dim: 2, noise_sd: 0.1, kernel: matern52, lengthscale: 0.2}
arms: {type: random, count: 500}
model: {kernel: problem}
policies: [eps-maxinfo, boltzmann-maxinfo, gp-ucb, gp-ts, eps-greedy, boltzmann, greedy, max-variance]
