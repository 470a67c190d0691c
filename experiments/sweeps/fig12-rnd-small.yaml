# A small version of fig12-rnd.yaml that fits one 2-core machine (about 25 minutes): pendulum-
# swingup (the paper's Fig. 4 task), 10k agent steps, 3 seeds; sac, maxinfosac with the
# information gain, and maxinfosac with both RNDs. docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig12-rnd-small.yaml --out runs/fig12-small
#   maxinfo sweep run runs/fig12-small && maxinfo sweep collect runs/fig12-small
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
zip:
  agent.name: [sac, maxinfosac, maxinfosac, maxinfosac]
  agent.bonus: [~, information-gain, rnd, rnd-disagreement]
labels: [sac, maxinfosac, maxinfosac-rnd, maxinfosac-maxrnd]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
