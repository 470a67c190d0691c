# The paper's Fig. 4 setting: pendulum-swingup, 5 seeds (seed-0 .. seed-4 in the output folder).
#   maxinfo deep train --config experiments/configs/deep-pendulum-swingup.yaml --agent sac --out runs/sac
#   maxinfo deep train --config experiments/configs/deep-pendulum-swingup.yaml --agent maxinfosac --out runs/mis
#   maxinfo plot runs/sac runs/mis --out runs/fig4
experiment: deep
env: {name: pendulum-swingup}
steps: 10000
replicates: 5
eval: {every: 1000, episodes: 5}
agent: {name: maxinfosac}
