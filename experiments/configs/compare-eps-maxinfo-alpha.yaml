# Base for comparing exploration schedules:
# maxinfo compare --base experiments/configs/compare-eps-maxinfo-alpha.yaml \
#     --vary policy.eps-maxinfo.epsilon.alpha=0.25,0.3333,0.5
experiment: bandit
horizon: 2000
replicates: 10
problem: {name: gp-sample, dim: 2, noise_sd: 0.1}
policies: [eps-maxinfo]
