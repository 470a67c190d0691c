#!/usr/bin/env bash
# The README's main job: set up, build (release preset) and run `maxinfo bandit` on its built-in
# default (gp-sample, RBF, d = 2, K = 500, T = 2000, 20 replicates, 7 policies; about a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release --target maxinfo
out="results/demo-bandit"
force=()
[ -d "$out" ] && force=(--force)  # the demo folder is ours to refresh; user runs are never overwritten
build/release/bin/maxinfo bandit --out "$out" "${force[@]}" "$@"
echo "plots: $out/regret.png $out/regret_loglog.png $out/simple_regret.png $out/exploration.png"
