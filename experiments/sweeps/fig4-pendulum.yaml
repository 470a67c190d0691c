# The paper's Fig. 4 setting: pendulum-swingup, 10k agent steps, 5 seeds, for sac, maxinfosac and
# sac-intrinsic (fixed lambda = 1: the control that separates the information bonus from beta's
# schedule). Each cell also writes coverage.csv (the visited (theta, theta-dot) grid).
# About 1.1 CPU-hours here (maxinfosac and sac-intrinsic ~28 steps/s, sac ~90, one core each).
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  agent.name: [sac, maxinfosac, sac-intrinsic]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
