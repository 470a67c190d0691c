#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer + ASan + UBSan) and runs every target of fuzz/ for
# SECONDS (default 60), MAXINFO_FUZZ_JOBS targets at a time (default 2), from a copy of its seed
# corpus in fuzz/corpus/<target>/ (the repository's corpus never grows). Any crash, leak, uncaught exception, allocation over 2 GiB or input that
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
# fuzz_one TARGET: runs TARGET on a copy of its corpus; prints its figures, or the tail of its log
# and FAILED.
fuzz_one() {
  local t="$1" dict=()
  cp -r "fuzz/corpus/$t" "$work/$t"
  mkdir -p "$findings/$t" "$work/tmp-$t"  # each target's scratch files in its own TMPDIR
  if [ -f "fuzz/dict/$t.dict" ]; then dict=(-dict="fuzz/dict/$t.dict"); fi
  if TMPDIR="$work/tmp-$t" ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" \
     UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
     "build/fuzz/bin/$t" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$findings/$t/" "${dict[@]}" "$work/$t" > "$work/$t.log" 2>&1; then
    echo "fuzz: $t for ${seconds} s: $(grep -E '^stat::(number_of_executed_units|average_exec_per_sec|slowest_unit_time_sec)' \
      "$work/$t.log" | tr -s ' \n' ' ')"
  else
    cp "$work/$t.log" "$findings/$t.log"
    echo "fuzz: $t FAILED; the last lines of its log (whole log: $findings/$t.log):"
    tail -n 40 "$work/$t.log"
    touch "$work/failed-$t"
  fi
}
export -f fuzz_one
export work findings seconds
# MAXINFO_FUZZ_JOBS targets at a time (default 2: one per core here); each reports when it ends.
printf '%s\n' "${targets[@]}" | xargs -P "${MAXINFO_FUZZ_JOBS:-2}" -I{} bash -c 'fuzz_one "$1"' _ {}
failed=()
for t in "${targets[@]}"; do [ -e "$work/failed-$t" ] && failed+=("$t"); done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]} (inputs under $findings/)"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, ${seconds} s each, no findings"
