#!/usr/bin/env bash
# The README's main job: set up, build (release preset) and run `maxinfo gp` on its built-in data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release --target maxinfo
out="results/demo-gp"
force=()
[ -d "$out" ] && force=(--force)  # the demo folder is ours to refresh; user runs are never overwritten
build/release/bin/maxinfo gp --out "$out" "${force[@]}" "$@"
echo "plot: $out/posterior.png"
