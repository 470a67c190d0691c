#!/usr/bin/env bash
# Wall time and peak RSS of the default `maxinfo bandit` run (the README's main job: gp-sample,
# RBF, d = 2, K = 500, T = 2000, 20 replicates, 7 policies) on 1 and 2 threads.
# Target: under 60 s on 2 cores. Results: docs/performance.md.
#
# Usage: benchmarks/bandits/default_run.sh [MAXINFO_BINARY]   (default build/release/bin/maxinfo)
# The run folders go to $BENCH_OUT (default: a fresh mktemp -d) and are left there.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${1:-$root/build/release/bin/maxinfo}"
out="${BENCH_OUT:-$(mktemp -d /tmp/bandit-default.XXXXXX)}"
[[ -x "$bin" ]] || { echo "default_run.sh: no executable at $bin (build the maxinfo target)" >&2; exit 1; }

echo "binary: $bin"
echo "date:   $(date -u)"
echo "nproc:  $(nproc)"
for threads in 1 2; do
  echo "load before the $threads-thread run: $(uptime)"
  /usr/bin/time -o "$out/time-$threads.txt" -f '%e s %M KB (user %U s, sys %S s)' \
    "$bin" bandit --out "$out/threads-$threads" --force --quiet --threads "$threads" \
    >"$out/stdout-$threads.txt"
  echo "threads=$threads: $(cat "$out/time-$threads.txt") (wall time, peak RSS)"
  echo "  of which the simulation (meta.json):$(grep -o '"run_seconds": [0-9.]*' \
    "$out/threads-$threads/meta.json" | cut -d: -f2) s; the rest is CSVs and plots"
done
# The results must not depend on the thread count (the run_seconds in meta.json and the time per
# step in summary.csv do, so compare the step traces).
if cmp -s "$out/threads-1/steps.csv" "$out/threads-2/steps.csv"; then
  echo "steps.csv: identical on 1 and 2 threads"
else
  echo "steps.csv: DIFFERS between 1 and 2 threads" >&2
fi
echo "summary (2 threads):"
cat "$out/stdout-2.txt"
echo "run folders: $out"
