# The paper's Fig. 9: MaxInfoRL on REDQ. sac, redq, maxinfosac and maxinforedq at the official
# budgets (250k agent steps after action repeat 2) on the registered sparse DMC tasks (the
# paper's hopper, walker and humanoid are not registered yet), 5 seeds. redq and maxinforedq run
# 20 updates per step with 10 critics: each of their cells costs ~50x a sac cell (975 CPU-hours
# in all, sweep plan). Meant for
# Slurm:
#   maxinfo sweep plan experiments/sweeps/fig9-redq.yaml --out runs/fig9
#   maxinfo sweep submit runs/fig9 --partition P --time 7-00:00:00 --max-running 40
command: deep train
base:
  steps: 250000
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
vary:
  env.name: [cartpole-swingup_sparse, reacher-hard]
  agent.name: [sac, redq, maxinfosac, maxinforedq]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "14-00:00:00"}
