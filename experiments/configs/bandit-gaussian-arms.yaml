# Independent Gaussian arms (no kernel): the MaxInfo rules on per-arm posteriors beside the
# classic index policies. maxinfo bandit --config experiments/configs/bandit-gaussian-arms.yaml
horizon: 5000
replicates: 50
problem: {name: gaussian-arms, noise_sd: 0.5, means: [0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1]}
model: {arm_prior_mean: 0.5, arm_prior_count: 1.0}
policies: [eps-maxinfo, boltzmann-maxinfo, ucb1, kl-ucb, ts, boltzmann-gumbel, eps-greedy, greedy]
