# The paper's Fig. 12: maxinfosac with RND in place of the information gain, against sac and
# maxinfosac. Both RNDs: textbook rnd (a predictor's error on a random network of the state
# reached) and rnd-disagreement (the official code's MaxRND: the spread of 5 predictor heads of a
# random network of [s, a]). Official budgets (250k agent steps), 5 seeds; meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig12-rnd.yaml --out runs/fig12
command: deep train
base:
  steps: 250000
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
vary:
  env.name: [cartpole-swingup_sparse, reacher-hard]
zip:
  agent.name: [sac, maxinfosac, maxinfosac, maxinfosac]
  agent.bonus: [~, information-gain, rnd, rnd-disagreement]
labels: [cartpole/sac, cartpole/maxinfosac, cartpole/maxinfosac-rnd, cartpole/maxinfosac-maxrnd,
         reacher/sac, reacher/maxinfosac, reacher/maxinfosac-rnd, reacher/maxinfosac-maxrnd]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 8G, time: "3-00:00:00"}
