#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer + ASan + UBSan) and runs every target of fuzz/ for
# SECONDS (default 60) from a copy of its seed corpus in fuzz/corpus/<target>/ (the repository's
# corpus never grows). Any crash, leak, uncaught exception, allocation over 2 GiB or input that
# takes over 1 s fails the script; the offending input is kept under build/fuzz/findings/.
#   usage: bash scripts/fuzz.sh [seconds-per-target] [target...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(fuzz_config fuzz_csv fuzz_mdp fuzz_arms fuzz_sweep fuzz_sweep_result); fi

cmake --preset fuzz > /dev/null
cmake --build --preset fuzz --target "${targets[@]}"

work="$(mktemp -d "${TMPDIR:-/tmp}/maxinfo-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
findings="build/fuzz/findings"
mkdir -p "$findings"
failed=()
for t in "${targets[@]}"; do
  cp -r "fuzz/corpus/$t" "$work/$t"
  mkdir -p "$findings/$t"
  echo "fuzz: $t for ${seconds} s"
  # Each target's scratch files go to its own TMPDIR, removed with $work.
  mkdir -p "$work/tmp-$t"
  dict=()
  if [ -f "fuzz/dict/$t.dict" ]; then dict=(-dict="fuzz/dict/$t.dict"); fi
  if TMPDIR="$work/tmp-$t" ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" \
     UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
     "build/fuzz/bin/$t" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$findings/$t/" "${dict[@]}" "$work/$t" > "$work/$t.log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec|slowest_unit_time_sec)' \
      "$work/$t.log" | tr -s ' \n' ' ' || true
    echo
  else
    echo "fuzz: $t FAILED; the last lines of its log (whole log: $findings/$t.log):"
    cp "$work/$t.log" "$findings/$t.log"
    tail -n 40 "$work/$t.log"
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]} (inputs under $findings/)"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, ${seconds} s each, no findings"
