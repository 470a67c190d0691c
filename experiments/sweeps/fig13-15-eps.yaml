# The paper's Figs. 13-15: eps-maxinfosac with the information gain, disagreement and curiosity
# as the intrinsic learner's reward, against sac and maxinfosac; Fig. 14's action costs K as a
# second axis (r -= K ||a||_2 per physics step). Official budgets (250k agent steps), 5 seeds;
# meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig13-15-eps.yaml --out runs/fig13
command: deep train
base:
  env: {name: cartpole-swingup_sparse}
  steps: 250000
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
vary:
  env.action_cost: [0.0, 0.1]
zip:
  agent.name: [sac, maxinfosac, eps-maxinfosac, eps-maxinfosac, eps-maxinfosac]
  agent.bonus: [~, ~, information-gain, disagreement, curiosity]
labels: [K0/sac, K0/maxinfosac, K0/eps-ig, K0/eps-disagreement, K0/eps-curiosity,
         K0.1/sac, K0.1/maxinfosac, K0.1/eps-ig, K0.1/eps-disagreement, K0.1/eps-curiosity]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "3-00:00:00"}
