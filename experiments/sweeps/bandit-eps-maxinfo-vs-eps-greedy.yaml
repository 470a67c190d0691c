# The open question: does eps-maxinfo (explore at the arm of largest posterior
# variance) beat eps-greedy (explore at a uniform arm) on the same schedule eps_t = t^(-1/3)?
# R_T and simple regret, paired over replicates (paired.csv: same problem draw for both), on
# gp-sample at d = 1, 2, 4, 6 (K = 500 random arms, T = 2000), and in continuous mode on
# hartmann6 and ackley at d = 6, where a uniform point is rarely near the optimum (T = 200,
# Matern-5/2 model; refitted every 10 steps on hartmann6; on ackley, whose values lie in about
# [-22, 0], with a fixed outputscale of 100 instead: the marginal-likelihood fit failed there (no
# L-BFGS start finite) for 2 of 3 seeds). 3 seeds x 10 replicates = 30 pairs per setting.
command: bandit
base:
  replicates: 10
  policies: [eps-maxinfo, eps-greedy]
  continuous: {candidates: 1000, evaluations: 300}
zip:
  problem.name: [gp-sample, gp-sample, gp-sample, gp-sample, hartmann6, ackley]
  problem.dim: [1, 2, 4, 6, auto, 6]
  problem.noise_sd: [0.1, 0.1, 0.1, 0.1, 0.05, 0.05]
  arms.type: [random, random, random, random, continuous, continuous]
  horizon: [2000, 2000, 2000, 2000, 200, 200]
  model.kernel: [rbf, rbf, rbf, rbf, matern52, matern52]
  model.lengthscale: [0.2, 0.2, 0.2, 0.2, 0.5, 0.5]
  model.outputscale: [1.0, 1.0, 1.0, 1.0, 1.0, 100.0]
  model.refit_every: [0, 0, 0, 0, 10, 0]
labels: [gp-sample d=1, gp-sample d=2, gp-sample d=4, gp-sample d=6, hartmann6 continuous,
         ackley d=6 continuous]
seeds: [2025, 2026, 2027]
resources: {cpus: 1, mem: 2G, time: "01:00:00"}
