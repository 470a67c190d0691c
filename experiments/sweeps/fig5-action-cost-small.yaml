# A small version of fig5-action-cost.yaml that fits one 2-core machine (about 40 minutes):
# pendulum-swingup, 10k agent steps, 3 seeds, the action cost K = 0.5 only (r -= K ||a||_2 per
# physics step; K = 0 is fig4-pendulum.yaml); sac, maxinfosac, and sac-intrinsic with the fixed
# weights lambda 0.1, 1 and 10. docs/deep.md has its table.
#   maxinfo sweep plan experiments/sweeps/fig5-action-cost-small.yaml --out runs/fig5-small
#   maxinfo sweep run runs/fig5-small && maxinfo sweep collect runs/fig5-small
command: deep train
base:
  steps: 10000
  eval: {every: 1000, episodes: 5}
  env: {name: pendulum-swingup, action_cost: 0.5}
zip:
  agent.name: [sac, maxinfosac, sac-intrinsic, sac-intrinsic, sac-intrinsic]
  agent.lambda: [1.0, 1.0, 0.1, 1.0, 10.0]
labels: [K0.5/sac, K0.5/maxinfosac, K0.5/lambda0.1, K0.5/lambda1, K0.5/lambda10]
seeds: [0, 1, 2]
resources: {cpus: 1, mem: 4G, time: "01:00:00"}
