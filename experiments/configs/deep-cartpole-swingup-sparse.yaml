# cartpole-swingup_sparse (the official code trains 250k agent steps), 5 seeds.
experiment: deep
env: {name: cartpole-swingup_sparse}
steps: 250000
replicates: 5
eval: {every: 10000, episodes: 5}
agent: {name: maxinfosac}
