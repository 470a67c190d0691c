# The paper's Fig. 1(a): sac against maxinfosac on the state-based tasks of the official configs
# (jaxrl examples/state_based/configs.yaml), each at its official budget in agent steps after
# action repeat, 5 seeds, aggregated across tasks by `sweep collect` (report/aggregate.md: IQM,
# probability of improvement, performance profiles). Only the registered tasks are here:
# finger-spin, finger-turn_hard, hopper-hop, walker-run, humanoid-* and quadruped-run are not
# registered yet. Meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig1-state.yaml --out runs/fig1
#   maxinfo sweep submit runs/fig1 --partition P --time 7-00:00:00
#   maxinfo sweep collect runs/fig1   # runs/fig1/report/aggregate.md
command: deep train
base:
  eval: {episodes: 5}
  checkpoint_every: 10000
zip:
  env.name: [cartpole-swingup_sparse, reacher-hard, cheetah-run, mountaincar-continuous]
  steps: [250000, 250000, 500000, 50000]
  eval.every: [10000, 10000, 10000, 1000]
vary:
  agent.name: [sac, maxinfosac]
# variants in grid order: vary's axes, then zip's, the last fastest
labels: [cartpole-swingup_sparse/sac, reacher-hard/sac, cheetah-run/sac, mountaincar-continuous/sac,
         cartpole-swingup_sparse/maxinfosac, reacher-hard/maxinfosac, cheetah-run/maxinfosac,
         mountaincar-continuous/maxinfosac]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "7-00:00:00"}
