# The paper's Fig. 1(a): sac against maxinfosac on the 12 state-based tasks of the official configs
# (jaxrl examples/state_based/configs.yaml), each at its official budget in agent steps after
# action repeat 2, 5 seeds, aggregated across tasks by `sweep collect` (report/aggregate.md: IQM,
# probability of improvement, performance profiles). The dmc_big tasks (humanoid-*,
# quadruped-run) use the official 1024-wide actor, critics and ensemble; the others 256. Meant
# for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig1-state.yaml --out runs/fig1
#   maxinfo sweep submit runs/fig1 --partition P --time 30-00:00:00
#   maxinfo sweep collect runs/fig1   # runs/fig1/report/aggregate.md
command: deep train
base:
  eval: {episodes: 5}
  checkpoint_every: 10000
zip:
  env.name: [cartpole-swingup_sparse, reacher-hard, finger-spin, hopper-hop, finger-turn_hard,
             walker-run, cheetah-run, humanoid-stand, humanoid-walk, humanoid-run, quadruped-run,
             mountaincar-continuous]
  steps: [250000, 250000, 250000, 500000, 500000, 500000, 500000, 2500000, 2500000, 2500000,
          2500000, 50000]
  eval.every: [10000, 10000, 10000, 10000, 10000, 10000, 10000, 10000, 10000, 10000, 10000, 1000]
  agent.hidden: [[256, 256], [256, 256], [256, 256], [256, 256], [256, 256], [256, 256],
                 [256, 256], [1024, 1024], [1024, 1024], [1024, 1024], [1024, 1024], [256, 256]]
  agent.ensemble.hidden: [[256, 256], [256, 256], [256, 256], [256, 256], [256, 256], [256, 256],
                          [256, 256], [1024, 1024], [1024, 1024], [1024, 1024], [1024, 1024],
                          [256, 256]]
vary:
  agent.name: [sac, maxinfosac]
# variants in grid order: vary's axes, then zip's, the last fastest
labels: [cartpole-swingup_sparse/sac, reacher-hard/sac, finger-spin/sac, hopper-hop/sac,
         finger-turn_hard/sac, walker-run/sac, cheetah-run/sac, humanoid-stand/sac,
         humanoid-walk/sac, humanoid-run/sac, quadruped-run/sac, mountaincar-continuous/sac,
         cartpole-swingup_sparse/maxinfosac, reacher-hard/maxinfosac, finger-spin/maxinfosac,
         hopper-hop/maxinfosac, finger-turn_hard/maxinfosac, walker-run/maxinfosac,
         cheetah-run/maxinfosac, humanoid-stand/maxinfosac, humanoid-walk/maxinfosac,
         humanoid-run/maxinfosac, quadruped-run/maxinfosac, mountaincar-continuous/maxinfosac]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 16G, time: "30-00:00:00"}
