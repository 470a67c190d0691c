#!/usr/bin/env bash
# Times two builds of the CLI on the same work, interleaved (old, new, old, new, ...) so machine
# noise hits both alike, and prints a markdown table of medians and the new/old ratio:
#   bandit   `maxinfo bandit --quiet` (the built-in default: 7 policies, 20 replicates, T = 2000)
#   tabular  `maxinfo tabular run --quiet` (the default DeepSea run: 6 agents x 5 replicates)
#   deep     `maxinfo deep train --env pendulum-swingup --agent maxinfosac --steps 600`, its
#            agent steps per second as meta.json records them (higher is better)
# Usage: bash benchmarks/library/before_after.sh OLD_BIN_DIR NEW_BIN_DIR [ROUNDS (default 3)]
# Each BIN_DIR holds maxinfo and maxinfo-deep. Both get --threads 1, so the ratio is per core.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 OLD_BIN_DIR NEW_BIN_DIR [ROUNDS]" >&2; exit 2; }
old="$1" new="$2" rounds="${3:-3}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# seconds BIN ARGS...: wall seconds of one run into a fresh folder.
seconds() {
  local bin="$1"; shift
  rm -rf "$work/run"
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" "$@" --quiet --threads 1 --out "$work/run" > /dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
deep_rate() {
  rm -rf "$work/run"
  "$1/maxinfo-deep" deep train --env pendulum-swingup --agent maxinfosac --steps 600 \
    --set eval.every=600 --set eval.episodes=1 --quiet --threads 1 --out "$work/run" > /dev/null
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps_per_second_last_session'])" \
    "$work/run/meta.json"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
declare -A res
for r in $(seq "$rounds"); do
  for side in old new; do
    dir=$([ $side = old ] && echo "$old" || echo "$new")
    res[bandit_$side]+="$(seconds "$dir/maxinfo" bandit)"$'\n'
    res[tabular_$side]+="$(seconds "$dir/maxinfo" tabular run)"$'\n'
    res[deep_$side]+="$(deep_rate "$dir")"$'\n'
  done
  echo "round $r of $rounds done" >&2
done
echo "| work | old | new | new / old |"
echo "|---|---|---|---|"
for w in bandit tabular deep; do
  o=$(printf '%s' "${res[${w}_old]}" | median) n=$(printf '%s' "${res[${w}_new]}" | median)
  unit=$([ $w = deep ] && echo " steps/s" || echo " s")
  printf '| %s | %.3f%s | %.3f%s | %.3f |\n' "$w" "$o" "$unit" "$n" "$unit" "$(echo "$n / $o" | bc -l)"
done
