# The paper's Fig. 9: MaxInfoRL on REDQ. sac, redq, maxinfosac and maxinforedq on the figure's
# domains, hopper, walker and humanoid (the paper names the domains only; these are the official
# configs' tasks of each: hopper-hop, walker-run, humanoid-walk), each at its official budget in
# agent steps after action repeat 2 (500k; humanoid 2.5M with the dmc_big 1024-wide networks),
# 5 seeds. redq and maxinforedq run 20 updates per step with 10 critics: each of their cells
# costs tens of sac cells (sweep plan prints the estimate). Meant for Slurm:
#   maxinfo sweep plan experiments/sweeps/fig9-redq.yaml --out runs/fig9
#   maxinfo sweep submit runs/fig9 --partition P --time 365-00:00:00 --max-running 60
#   maxinfo sweep collect runs/fig9   # per task, and the aggregate across the three
command: deep train
base:
  eval: {every: 10000, episodes: 5}
  checkpoint_every: 10000
zip:
  env.name: [hopper-hop, walker-run, humanoid-walk]
  steps: [500000, 500000, 2500000]
  agent.hidden: [[256, 256], [256, 256], [1024, 1024]]
  agent.ensemble.hidden: [[256, 256], [256, 256], [1024, 1024]]
vary:
  agent.name: [sac, redq, maxinfosac, maxinforedq]
# variants in grid order: vary's axes, then zip's, the last fastest
labels: [hopper-hop/sac, walker-run/sac, humanoid-walk/sac, hopper-hop/redq, walker-run/redq,
         humanoid-walk/redq, hopper-hop/maxinfosac, walker-run/maxinfosac,
         humanoid-walk/maxinfosac, hopper-hop/maxinforedq, walker-run/maxinforedq,
         humanoid-walk/maxinforedq]
seeds: [0, 1, 2, 3, 4]
resources: {cpus: 1, mem: 16G, time: "365-00:00:00"}
