# A small version of fig1-state.yaml that fits one 2-core machine (about 30 minutes): sac against
# maxinfosac on three short tasks at 10k agent steps, 3 seeds, aggregated across tasks by
# `sweep collect` (report/aggregate.md). docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig1-state-small.yaml --out runs/fig1-small
#   maxinfo sweep run runs/fig1-small && maxinfo sweep collect runs/fig1-small
command: deep train
base:
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  agent.name: [sac, maxinfosac]
  env.name: [pendulum-swingup, cartpole-swingup, mountaincar-continuous]
# variants in grid order: the last axis fastest
labels: [sac/pendulum-swingup, sac/cartpole-swingup, sac/mountaincar-continuous,
         maxinfosac/pendulum-swingup, maxinfosac/cartpole-swingup,
         maxinfosac/mountaincar-continuous]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
