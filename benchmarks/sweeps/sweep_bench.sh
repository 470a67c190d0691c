#!/usr/bin/env bash
# The sweep targets of docs/performance.md ("Sweeps"), measured in one run on this machine:
#   1. the local backend keeps both cores busy: wall(--jobs 2) / wall(--jobs 1) on 8 CPU-bound
#      bandit cells, median of 3 alternating rounds (target <= 0.55);
#   2. the overhead of a cell beyond its own work: N tiny cells through `sweep run --jobs 1`
#      against the same N runs as direct `maxinfo bandit` commands (target < 50 ms per cell);
#   3. `sweep collect` over 500 bandit cells of the default size (target < 3 s): one default cell
#      is run, and its sweep_result.json is copied into the other 499 cells (collect reads only
#      that file), then collect is timed with its peak memory.
# Usage: bash benchmarks/sweeps/sweep_bench.sh [MAXINFO_BINARY]   (default build/ci/bin/maxinfo)
set -euo pipefail
M="$(realpath "${1:-build/ci/bin/maxinfo}")"
W="$(mktemp -d /tmp/maxinfo-sweep-bench.XXXXXX)"
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
# time_collect TEXT DIR: `sweep collect DIR` three times under GNU time, a line "TEXT, round N:
# S s, peak RSS M MB" each (performance_page.py reads these lines).
time_collect() {
  for round in 1 2 3; do
    /usr/bin/time -f '%e %M' -o "$W/time.txt" "$M" sweep collect --quiet "$2" > /dev/null
    read -r secs kb < "$W/time.txt"
    printf '%s, round %d: %.2f s, peak RSS %d MB (target < 3 s)\n' "$1" "$round" "$secs" \
      $((kb / 1024))
  done
}
echo "maxinfo: $M ($("$M" --version)); $(nproc) cores; $(date -u +%FT%TZ)"

# 1. parallel efficiency: 8 cells, 3 rounds alternating --jobs 1 and --jobs 2, median ratio.
# K = 40 arms keeps each cell CPU-bound (its matrices fit in cache); at K = 500 two cells
# contend for memory, and two plain shell loops of direct runs scale no better (0.545 here).
cat > "$W/cpu.yaml" <<'YAML'
command: bandit
base: {horizon: 3000, replicates: 3, policies: [eps-maxinfo, gp-ucb], arms: {count: 40}}
vary: {problem.noise_sd: [0.05, 0.1, 0.15, 0.2]}
seeds: [0, 1]
YAML
ratios=() shells=()
for round in 1 2 3; do
  for jobs in 1 2; do
    rm -rf "$W/cpu$jobs"
    "$M" sweep plan --quiet "$W/cpu.yaml" --out "$W/cpu$jobs" > /dev/null
    t0=$(now); "$M" sweep run --quiet --jobs $jobs "$W/cpu$jobs"; t1=$(now)
    eval "wall$jobs=$(echo "$t1 - $t0" | bc -l)"
  done
  r=$(echo "$wall2 / $wall1" | bc -l)
  ratios+=("$r")
  # the machine's own scaling on the same 8 runs: two shell loops of direct runs, no sweep
  t0=$(now)
  for half in 0 1; do
    (for v in 0 1 2 3; do
       [ $((v % 2)) -eq $half ] || continue
       for seed in 0 1; do
         "$M" bandit --quiet --config "$W/cpu$jobs/cells/000/config.yaml" --seed $seed \
           --set problem.noise_sd=0.0$((v + 5)) --threads 1 --out "$W/shell-$round-$v-$seed" > /dev/null
       done
     done) &
  done
  wait
  t1=$(now)
  shell=$(echo "($t1 - $t0) / $wall1" | bc -l)
  shells+=("$shell")
  printf '1. round %d, 8 CPU-bound cells: --jobs 1 %.2f s, --jobs 2 %.2f s, ratio %.3f; two shell loops: %.3f\n' \
    "$round" "$wall1" "$wall2" "$r" "$shell"
done
printf '   median ratio %.3f (target <= 0.55); the machine itself, two shell loops: %.3f\n' \
  "$(printf '%s\n' "${ratios[@]}" | sort -g | sed -n 2p)" "$(printf '%s\n' "${shells[@]}" | sort -g | sed -n 2p)"
cmp -s "$W/cpu1/cells/007/steps.csv" "$W/cpu2/cells/007/steps.csv" && echo "   (same steps.csv either way)"

# 2. per-cell overhead
N=40
cat > "$W/tiny-base.yaml" <<'YAML'
horizon: 20
replicates: 1
policies: [greedy]
problem: {name: gaussian-arms, means: [0.1, 0.5, 0.9]}
YAML
seeds=$(seq -s, 0 $((N - 1)))
printf 'command: bandit\nconfig: tiny-base.yaml\nvary: {problem.noise_sd: [0.1]}\nseeds: [%s]\n' "$seeds" > "$W/tiny.yaml"
"$M" sweep plan --quiet "$W/tiny.yaml" --out "$W/tiny" > /dev/null
t0=$(now); "$M" sweep run --quiet --jobs 1 "$W/tiny"; t1=$(now)
t2=$(now)
for s in $(seq 0 $((N - 1))); do
  "$M" bandit --quiet --config "$W/tiny-base.yaml" --set problem.noise_sd=0.1 --seed "$s" \
    --threads 1 --out "$W/direct-$s" > /dev/null
done
t3=$(now)
sweep=$(echo "$t1 - $t0" | bc -l) direct=$(echo "$t3 - $t2" | bc -l)
printf '2. %d tiny cells: sweep run %.2f s, %d direct runs %.2f s: overhead %.1f ms per cell (target < 50)\n' \
  $N "$sweep" $N "$direct" "$(echo "($sweep - $direct) * 1000 / $N" | bc -l)"
# the fixed part alone: `sweep cell` on a done cell starts, reads sweep.yaml and finds the result
t0=$(now)
for s in $(seq 0 $((N - 1))); do "$M" sweep cell "$W/tiny" "$s" > /dev/null; done
t1=$(now)
printf '   sweep cell on a done cell (process start, plan, state): %.1f ms each\n' \
  "$(echo "($t1 - $t0) * 1000 / $N" | bc -l)"

# 3. collect over 500 default-size cells
printf 'command: bandit\nvary: {problem.noise_sd: [0.05, 0.06, 0.07, 0.08, 0.09, 0.1, 0.11, 0.12, 0.13, 0.14]}\nseeds: [%s]\n' \
  "$(seq -s, 0 49)" > "$W/big.yaml"
"$M" sweep plan --quiet "$W/big.yaml" --out "$W/big" > /dev/null
t0=$(now); "$M" sweep cell "$W/big" 0 --quiet > /dev/null; t1=$(now)
printf '3. one default-size cell (7 policies x 20 replicates x 2000 steps): %.1f s, result file %s bytes\n' \
  "$(echo "$t1 - $t0" | bc -l)" "$(stat -c %s "$W/big/cells/000/sweep_result.json")"
for d in "$W"/big/cells/*; do
  [ -e "$d/sweep_result.json" ] || cp "$W/big/cells/000/sweep_result.json" "$d/"
done
sync
time_collect "   collect over 500 cells" "$W/big"

# 4. collect with the aggregate across tasks over 500 deep cells (5 tasks x 4 agents x 25 seeds),
# default 2000 bootstrap resamples: each cell's sweep_result.json (a final return and a 25-point
# curve, as a 250k-step run evaluated every 10k steps writes) is made up here, since collect
# reads nothing else.
printf 'command: deep train\nvary:\n  env.name: [pendulum-swingup, cartpole-swingup, cartpole-swingup_sparse, reacher-hard, cheetah-run]\n  agent.name: [sac, maxinfosac, redq, maxinforedq]\nseeds: [%s]\n' \
  "$(seq -s, 0 24)" > "$W/deep.yaml"
"$M" sweep plan --quiet "$W/deep.yaml" --out "$W/deep" > /dev/null
python3 - "$W/deep" <<'PY'
import json, os, random, sys
d = sys.argv[1]
agents = ["sac", "maxinfosac", "redq", "maxinforedq"]  # the last axis, fastest; 25 seeds a variant
rng = random.Random(0)
for i, folder in enumerate(sorted(os.listdir(f"{d}/cells"))):
    agent = agents[(i // 25) % 4]
    final = rng.uniform(0, 1000)
    xs = [10000.0 * (k + 1) for k in range(25)]
    curve = [final * (k + 1) / 25 for k in range(25)]
    json.dump({"metric": "final evaluation return", "x_label": "agent steps",
               "y_label": "evaluation return", "higher_is_better": True,
               "scores": [{"method": agent, "n": 1, "mean": final, "se": 0.0,
                           "per_replicate": {"final_return": [final]}}],
               "curves": [{"method": agent, "n": 1, "x": xs, "mean": curve,
                           "se": [0.0] * 25}]},
              open(f"{d}/cells/{folder}/sweep_result.json", "w"))
PY
sync
time_collect "4. collect with the aggregate over 500 deep cells" "$W/deep"
