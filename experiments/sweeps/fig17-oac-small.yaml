# A small version of fig17-oac.yaml that fits one 2-core machine (about 20 minutes): pendulum-
# swingup (the paper's Fig. 4 task), 10k agent steps, 3 seeds; sac, oac, maxinfooac and
# maxinfosac. docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig17-oac-small.yaml --out runs/fig17-small
#   maxinfo sweep run runs/fig17-small && maxinfo sweep collect runs/fig17-small
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  agent.name: [sac, oac, maxinfooac, maxinfosac]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
