# The paper's Fig. 17: OAC against maxinfosac and MaxInfoOAC (maxinfosac exploring with OAC's
# shift at the official torch code's beta_UB 1, delta 2), with sac as the reference. Official
# budgets (250k agent steps), 5 seeds; meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig17-oac.yaml --out runs/fig17
command: deep train
base:
  steps: 250000
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
vary:
  env.name: [cartpole-swingup_sparse, reacher-hard]
  agent.name: [sac, oac, maxinfooac, maxinfosac]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "3-00:00:00"}
