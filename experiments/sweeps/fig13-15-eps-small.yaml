# A small version of fig13-15-eps.yaml that fits one 2-core machine (about 25 minutes): pendulum-
# swingup (the paper's Fig. 4 task), 10k agent steps, 3 seeds; eps-maxinfosac with the
# information gain, disagreement and curiosity as the intrinsic learner's reward, against
# maxinfosac. docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig13-15-eps-small.yaml --out runs/fig13-small
#   maxinfo sweep run runs/fig13-small && maxinfo sweep collect runs/fig13-small
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
zip:
  agent.name: [maxinfosac, eps-maxinfosac, eps-maxinfosac, eps-maxinfosac]
  agent.bonus: [information-gain, information-gain, disagreement, curiosity]
labels: [maxinfosac, eps-ig, eps-disagreement, eps-curiosity]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
