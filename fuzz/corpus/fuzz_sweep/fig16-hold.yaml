# The paper's Fig. 16: eps-MaxInfoRL switching between the extrinsic and the intrinsic policy
# every step (hold 1) or every 32 steps (hold 32), on pendulum-swingup, 5 seeds, 10k steps.
command: deep train
base:
  env: {name: pendulum-swingup}
  agent: {name: eps-maxinfosac}
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  agent.hold_steps: [1, 32]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
