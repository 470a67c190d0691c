#!/usr/bin/env bash
# The README's test command (what CI runs): set up, then, in this order:
#   1. ci preset (optimised, warnings as errors): build, run the unit, theory and deep labels
#      (two tests at a time);
#      the deep label again with MAXINFO_SGEMM=torch (torch's products, not oneDNN's); the cluster
#      label against a real single-node Slurm (scripts/slurm.sh start, ctest, scripts/slurm.sh
#      stop): Slurm failing to start, or no cluster test, fails that phase; then the ci build
#      installed to build/ci-prefix and examples/ built against it out of tree with the deep
#      component (scripts/consumer.sh);
#   2. nodeep preset (-DMAXINFO_WITH_DEEP=OFF, -march=x86-64-v3): the libraries, maxinfo and
#      test_cli_common, the CliCommon tests, install, and examples/ built against it with default flags,
#      plain and under ASan; then its Debian package (scripts/package.sh: cpack -G DEB, unpacked,
#      its maxinfo run and examples/ built against it);
#   3. sanitize preset (ASan + UBSan, fail hard): build the test binaries that do not link
#      libtorch and run each once, two at a time (the unit and theory labels, and test_deep:
#      MuJoCo envs);
#   4. scripts/fuzz.sh: every libFuzzer target of fuzz/ for MAXINFO_FUZZ_SECONDS (default 30) s,
#      two at a time.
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

# The test binaries without libtorch (tests/*/CMakeLists.txt): the unit and theory labels, and
# test_deep (label deep: environments on MuJoCo). test_cli and test_tabular also build the maxinfo
# binaries they run.
# Longest first: test_sanitize runs two at a time, each binary as the previous one ends.
sanitize_tests=(cli/test_cli bandits/test_bandits_theory tabular/test_tabular_theory gp/test_gp
                bandits/test_bandits tabular/test_tabular core/test_core deep/test_deep
                cli/test_cli_common)
build_ci() { cmake --preset ci > /dev/null && cmake --build --preset ci; }
# Two tests at a time, except those that time signals and kills against a reference run
# (RUN_SERIAL: maxinfo_add_test's SERIAL in tests/CMakeLists.txt), which run alone.
test_ci() {
  ctest --test-dir build/ci -j2 -L 'unit|theory|deep|python' -LE cluster --output-on-failure \
    --timeout 900 "$@"
}
# The cluster label runs against the Slurm of scripts/slurm.sh, stopped again however ctest ends.
test_cluster() {
  local n rc slurm_conf="${MAXINFO_SLURM_DIR:-/tmp/maxinfo-slurm}/slurm.conf"
  n=$(ctest --test-dir build/ci -N -L cluster | sed -n 's/^Total Tests: *\([0-9]*\).*/\1/p')
  if [ "${n:-0}" -eq 0 ]; then echo "test.sh: no tests carry the cluster label"; return 1; fi
  trap 'bash scripts/slurm.sh stop; exit 130' INT TERM
  if bash scripts/slurm.sh start; then
    SLURM_CONF="$slurm_conf" ctest --test-dir build/ci -L cluster --output-on-failure --timeout 1200
    rc=$?
  else
    rc=1
  fi
  bash scripts/slurm.sh stop
  trap - INT TERM
  return $rc
}
# The deep label on torch's own products (deep/nets/gemm.hpp): the path taken where oneDNN is absent.
# Left to the oneDNN run: SAC's two learning checks on the gym pendulum (most of the deep label's
# time; whether SAC learns does not depend on which library multiplies, and that the two paths'
# products agree is test_deep_nets' DeepNetsGemm, which runs here too), and the CLI's
# random-moment signal test (90 s), whose product-level counterpart
# DeepNetsSignals.AStopSignalDuringProductsChangesNoNumberAndNoHeap runs here on torch's path.
test_torch_products() {
  MAXINFO_SGEMM=torch ctest --test-dir build/ci -j2 -L deep -LE cluster --output-on-failure \
    --timeout 900 -E '^(Trainer\.Sac(ReachesMinus300OnGymPendulum|WithAVanishingLearningRate)|CliDeepReliability\.StopSignalsAtRandomMoments)'
}
# Without deep/: the libraries, the maxinfo binary and test_cli_common (its CliCommon tests check
# that the deep commands say they are not built); every other test already ran on the same sources
# in the ci build. Then the install and examples/ against it (scripts/consumer.sh).
build_nodeep() {
  cmake --preset nodeep > /dev/null &&
    cmake --build --preset nodeep --target maxinfo test_cli_common
}
test_nodeep() {
  ctest --test-dir build/nodeep -R '^CliCommon\.' --output-on-failure --timeout 900 &&
    bash scripts/consumer.sh build/nodeep build/nodeep-prefix --asan &&
    bash scripts/package.sh build/nodeep
}
build_sanitize() {
  cmake --preset sanitize > /dev/null &&
    cmake --build --preset sanitize --target "${sanitize_tests[@]##*/}"
}
# Each binary runs once, from its build folder as ctest would, rather than one process per test
# through ctest: a suite's shared setup (GpSampleTheory runs two whole bandit experiments) then
# runs once instead of once per test (through ctest, each of its 10 tests took over 8 minutes here).
# Two binaries run at a time (xargs -P 2), each reporting as it ends; a failure prints its output.
# An item BINARY@K/N runs the K-th of N gtest shards of BINARY (the longest, test_cli, is split
# in two so that neither lane waits on it alone).
sanitize_one() {
  local item="$1" t shard="" start log
  t="${item%@*}"
  [ "$t" != "$item" ] && shard="${item##*@}"
  log="build/sanitize/logs/${item//[\/@]/_}.log"
  start=$(date +%s)
  if (cd "build/sanitize/tests/$(dirname "$t")" &&
      if [ -n "$shard" ]; then
        export GTEST_SHARD_INDEX="${shard%/*}" GTEST_TOTAL_SHARDS="${shard#*/}"
      fi &&
      ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1" \
      UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
      timeout 1800 "./$(basename "$t")" --gtest_brief=1) > "$log" 2>&1; then
    echo "-- $item: passed ($(($(date +%s) - start)) s)"
  else
    echo "-- $item: FAILED ($(($(date +%s) - start)) s); its output:"
    cat "$log"
    return 1
  fi
}
test_sanitize() {
  mkdir -p build/sanitize/logs
  export -f sanitize_one
  local items=()
  for t in "${sanitize_tests[@]}"; do
    if [ "$t" = cli/test_cli ]; then items+=("$t@0/2" "$t@1/2"); else items+=("$t"); fi
  done
  printf '%s\n' "${items[@]}" | xargs -P 2 -I{} bash -c 'sanitize_one "$1"' _ {}
}

if phase "ci build" build_ci; then
  phase "ci tests" test_ci "$@"
  phase "torch products" test_torch_products
  phase "cluster tests" test_cluster
  phase "deep consumer" bash scripts/consumer.sh build/ci build/ci-prefix --deep
else
  skip "ci tests"
  skip "torch products"
  skip "cluster tests"
  skip "deep consumer"
fi
if phase "nodeep build" build_nodeep; then phase "nodeep tests" test_nodeep; else skip "nodeep tests"; fi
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
