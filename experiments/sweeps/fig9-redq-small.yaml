# A small version of fig9-redq.yaml that fits one 2-core machine (about an hour): pendulum-
# swingup (the paper's Fig. 4 task), 10k agent steps, 3 seeds; sac, redq, maxinfosac and
# maxinforedq. redq and maxinforedq keep their UTD 20 and 10 critics; to fit, every agent's
# networks (actor, critics, ensemble) are 128 wide instead of 256, which costs a quarter of the
# multiply-adds. docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig9-redq-small.yaml --out runs/fig9-small
#   maxinfo sweep run runs/fig9-small --jobs 2 && maxinfo sweep collect runs/fig9-small
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
  agent:
    hidden: [128, 128]
    ensemble: {hidden: [128, 128]}  # the MaxInfo agents' dynamics ensemble
vary:
  agent.name: [sac, redq, maxinfosac, maxinforedq]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "02:00:00"}
