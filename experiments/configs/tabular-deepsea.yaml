# DeepSea N = 10 (bsuite), deep exploration: maxinfo tabular run --config experiments/configs/tabular-deepsea.yaml
# Also a compare base: maxinfo compare --base experiments/configs/tabular-deepsea.yaml \
#     --vary env.size=6,8,10
experiment: tabular
env: {name: deepsea, size: 10}
episodes: 500
replicates: 5
agents: [maxinfo-soft, psrl, q-learning]
