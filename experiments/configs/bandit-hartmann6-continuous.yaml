# Hartmann-6 on [0,1]^6, continuous mode: each GP policy maximises its criterion over the box
# (DIRECT-L then L-BFGS); hyperparameters refitted by marginal likelihood every 10 steps.
# maxinfo bandit --config experiments/configs/bandit-hartmann6-continuous.yaml
horizon: 200
replicates: 5
problem: {name: hartmann6, noise_sd: 0.05}
arms: {type: continuous}
model: {kernel: matern52, lengthscale: 0.5, outputscale: 1.0, refit_every: 10, refit_restarts: 2}
continuous: {candidates: 1000, evaluations: 300}
policies:
  - eps-maxinfo
  - {name: boltzmann-maxinfo, tau: {type: power, c: 0.5, alpha: 0.5}}
  - gp-ucb
  - gp-ts
  - eps-greedy
  - greedy
