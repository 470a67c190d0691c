# docs/bandits.md's search for a setting where eps-maxinfo beats eps-greedy on R_T: gp-sample
# (RBF, K = 500, T = 2000) at d = 1 and 2, varying the lengthscale, the schedule's constant c
# (eps_t = c t^(-1/3), both policies) and the noise, prior and model set together. 20 replicates
# at seed 2025; paired.csv has the paired t of R_T(eps-maxinfo) - R_T(eps-greedy).
command: bandit
base:
  replicates: 20
  policies: [eps-maxinfo, eps-greedy]
vary:
  problem.dim: [1, 2]
zip:
  problem.lengthscale: [0.05, 0.1, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
  model.lengthscale: [0.05, 0.1, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
  policy.eps-maxinfo.epsilon.c: [1, 1, 1, 0.05, 0.1, 0.2, 0.5, 1, 1, 1]
  policy.eps-greedy.epsilon.c: [1, 1, 1, 0.05, 0.1, 0.2, 0.5, 1, 1, 1]
  problem.noise_sd: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.01, 0.5, 1.0]
  model.noise_sd: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.01, 0.5, 1.0]
labels: [d=1 l=0.05, d=1 l=0.1, d=1 default, d=1 c=0.05, d=1 c=0.1, d=1 c=0.2, d=1 c=0.5,
         d=1 noise=0.01, d=1 noise=0.5, d=1 noise=1.0,
         d=2 l=0.05, d=2 l=0.1, d=2 default, d=2 c=0.05, d=2 c=0.1, d=2 c=0.2, d=2 c=0.5,
         d=2 noise=0.01, d=2 noise=0.5, d=2 noise=1.0]
seeds: [2025]
resources: {cpus: 1, mem: 2G, time: "00:30:00"}
