#!/usr/bin/env bash
# The experiments of docs/deep.md: 5 seeds each of sac and maxinfosac on
# pendulum-swingup and cartpole-swingup_sparse, 10k agent steps, evaluation every 1000 steps,
# then the combined plots. About 70 minutes on 2 cores (two runs at a time).
# Usage: scripts/deep_experiments.sh [BINARY] [OUT]   (ctest label `slow`; not run in CI)
set -euo pipefail
bin="${1:-build/release/bin/maxinfo}"
out="${2:-results/deep-experiments}"
steps="${DEEP_STEPS:-10000}"
mkdir -p "$out"
for env in pendulum-swingup cartpole-swingup_sparse; do
  for agent in sac maxinfosac; do
    "$bin" deep train --quiet --env "$env" --agent "$agent" --steps "$steps" --set replicates=5 \
      --set eval.every=1000 --threads 1 --force --out "$out/$env-$agent" &
  done
  wait
  "$bin" plot "$out/$env-sac" "$out/$env-maxinfosac" --out "$out/$env-plots"
done
