# The paper's Fig. 2 state-based sparse tasks with the official budgets in agent steps (after
# action repeat 2): cartpole-swingup_sparse and reacher-hard 250k, cheetah-run 500k; point_mass-easy
# is not in the official configs and gets 250k like the other sparse tasks. sac, maxinfosac and
# eps-maxinfosac, 5 seeds: 60 cells, hundreds of CPU-hours. Meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig2-sparse.yaml --out runs/fig2
#   maxinfo sweep submit runs/fig2 --partition P --time 2-00:00:00 --max-running 30
command: deep train
base:
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
zip:
  env.name: [cartpole-swingup_sparse, reacher-hard, point_mass-easy, cheetah-run]
  steps: [250000, 250000, 250000, 500000]
vary:
  agent.name: [sac, maxinfosac, eps-maxinfosac]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "3-00:00:00"}
