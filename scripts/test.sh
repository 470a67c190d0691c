#!/usr/bin/env bash
# The README's test command (what CI runs): set up, then
#   1. ci preset (optimised, warnings as errors): build, run the unit, theory and deep labels;
#   2. sanitize preset (ASan + UBSan, fail hard): build the tests that do not link libtorch and
#      run them (the unit and theory labels, and test_deep: environments on MuJoCo);
#   3. scripts/fuzz.sh: every libFuzzer target of fuzz/ for MAXINFO_FUZZ_SECONDS (default 30) s.
# A failing phase fails the script; the phases after it still run (a test phase is skipped when
# its build failed), and a breakdown of each phase's seconds is printed at the end.
# Extra arguments go to the ci phase's ctest.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1

names=() secs=() results=()
failed=0
# phase NAME COMMAND...: runs COMMAND, records its seconds and whether it passed.
phase() {
  local name="$1" start rc
  shift
  echo "== test.sh: $name"
  start=$(date +%s)
  "$@"
  rc=$?
  names+=("$name") secs+=($(($(date +%s) - start)))
  if [ $rc -eq 0 ]; then results+=(ok); else results+=("FAILED (exit $rc)") failed=1; fi
  return $rc
}
skip() { names+=("$1") secs+=(0) results+=("skipped: its build failed"); }

# The test binaries without libtorch (tests/*/CMakeLists.txt); test_cli and test_tabular also
# build the maxinfo binaries they run.
sanitize_targets=(test_core test_gp test_bandits test_bandits_theory test_tabular
                  test_tabular_theory test_cli test_deep)
build_ci() { cmake --preset ci > /dev/null && cmake --build --preset ci; }
test_ci() { ctest --test-dir build/ci -L 'unit|theory|deep' --output-on-failure --timeout 900 "$@"; }
build_sanitize() {
  cmake --preset sanitize > /dev/null &&
    cmake --build --preset sanitize --target "${sanitize_targets[@]}"
}
# -L deep with -E _NOT_BUILT: the deep tests that were built here (test_deep), not the libtorch
# ones (gtest_discover_tests' placeholders for unbuilt binaries).
test_sanitize() {
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1" \
    UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    ctest --test-dir build/sanitize -L 'unit|theory|deep' -E '_NOT_BUILT$' \
    --output-on-failure --timeout 1800
}

if phase "ci build" build_ci; then phase "ci tests" test_ci "$@"; else skip "ci tests"; fi
if phase "sanitize build" build_sanitize; then phase "sanitize tests" test_sanitize; else skip "sanitize tests"; fi
build_fuzz() { cmake --preset fuzz > /dev/null && cmake --build --preset fuzz --target fuzzers; }
if phase "fuzz build" build_fuzz; then
  phase "fuzz run" bash scripts/fuzz.sh "${MAXINFO_FUZZ_SECONDS:-30}"
else
  skip "fuzz run"
fi

echo "== test.sh: time per phase"
total=0
for i in "${!names[@]}"; do
  printf '  %-20s %6d s  %s\n' "${names[$i]}" "${secs[$i]}" "${results[$i]}"
  total=$((total + secs[i]))
done
printf '  %-20s %6d s\n' "total" "$total"
exit $failed
