# The paper's Fig. 5 question on pendulum-swingup: is maxinfosac's tuned beta more robust to the
# reward's scale than a fixed weight? maxinfosac against sac-intrinsic with lambda 0.1, 1 and 10
# (and sac), under action costs K in {0, 0.25, 0.5} (r -= K ||a||_2 per physics step; the larger
# costs are meant to be where SAC stops swinging up: check with the K = 0.25 and 0.5 sac cells).
# 10k agent steps (the paper's Fig. 4 budget), 5 seeds: small enough for one machine.
#   maxinfo sweep plan experiments/sweeps/fig5-action-cost.yaml --out runs/fig5
#   maxinfo sweep run runs/fig5
command: deep train
base:
  env: {name: pendulum-swingup}
  steps: 10000
  eval: {every: 1000, episodes: 5}
vary:
  env.action_cost: [0.0, 0.25, 0.5]
zip:
  agent.name: [sac, maxinfosac, sac-intrinsic, sac-intrinsic, sac-intrinsic]
  agent.lambda: [1.0, 1.0, 0.1, 1.0, 10.0]
labels: [K0/sac, K0/maxinfosac, K0/lambda0.1, K0/lambda1, K0/lambda10,
         K0.25/sac, K0.25/maxinfosac, K0.25/lambda0.1, K0.25/lambda1, K0.25/lambda10,
         K0.5/sac, K0.5/maxinfosac, K0.5/lambda0.1, K0.5/lambda1, K0.5/lambda10]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 4G, time: "02:00:00"}
