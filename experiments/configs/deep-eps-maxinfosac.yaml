# eps-maxinfosac on pendulum-swingup, 3 seeds: the base of
#   maxinfo compare --base experiments/configs/deep-eps-maxinfosac.yaml --vary agent.hold_steps=1,32
experiment: deep
env: {name: pendulum-swingup}
steps: 20000
replicates: 3
eval: {every: 2000, episodes: 5}
agent:
  name: eps-maxinfosac
  hold_steps: 1
