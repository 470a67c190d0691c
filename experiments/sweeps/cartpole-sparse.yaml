# docs/deep.md's cartpole-swingup_sparse run: sac and maxinfosac, 10k agent steps (4% of the
# official 250k: the beginning of the curve only), evaluation every 1000 steps over 5 episodes,
# seeds 0-4. About 0.65 CPU-hours here.
command: deep train
base:
  env: {name: cartpole-swingup_sparse}
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  agent.name: [sac, maxinfosac]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
