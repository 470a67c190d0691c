#!/usr/bin/env bash
# Installs a built maxinfo to a prefix and builds examples/ against it as an out-of-tree project
# (find_package(maxinfo COMPONENTS ...)) with that project's own default flags, then runs each
# example. Usage: bash scripts/consumer.sh BUILD_DIR PREFIX [--deep] [--asan] [--installed]
#   --deep: also the MaxInfoSAC example (the deep component);
#   --installed: PREFIX already holds maxinfo (an unpacked .deb, scripts/package.sh): use it as
#           it is instead of installing BUILD_DIR there (BUILD_DIR then only holds the builds);
#   --asan: then a second copy built with -fsanitize=address,undefined (the libraries are not),
#           which must run clean too. Both copies are needed: under ASan, Eigen hand-aligns every
#           block in every translation unit (it trusts malloc only without the sanitizer), which
#           hides an alignment-ABI mismatch; the plain copy is the one that aborts on it.
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: bash scripts/consumer.sh BUILD_DIR PREFIX [--deep] [--asan] [--installed]"
[ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
build="$1" prefix="$2"
shift 2
deep=OFF asan=0 installed=0
for a in "$@"; do
  case "$a" in
    --deep) deep=ON ;;
    --asan) asan=1 ;;
    --installed) installed=1 ;;
    *) echo "scripts/consumer.sh: unknown option '$a' (--deep, --asan, --installed)" >&2; exit 2 ;;
  esac
done
if [ $installed = 0 ]; then
  rm -rf "$prefix"
  cmake --install "$build" --prefix "$prefix" > /dev/null
fi
export ASAN_OPTIONS="detect_leaks=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
run() { echo "-- $*"; "$@"; }
# consume OUT FLAGS: examples/ configured into OUT with CMAKE_CXX_FLAGS=FLAGS, built and run.
consume() {
  local out="$1" flags="$2"
  rm -rf "$out"
  # No CMAKE_BUILD_TYPE and no -march: the compiler's defaults, as a consumer's project has them.
  cmake -S examples -B "$out" -G Ninja -DCMAKE_PREFIX_PATH="$(realpath "$prefix")" \
    -DMAXINFO_EXAMPLES_DEEP="$deep" -DCMAKE_CXX_FLAGS="$flags" > /dev/null
  cmake --build "$out" -j2
  run "$out/gp_posterior"
  run "$out/bandit_eps_maxinfo"
  run "$out/tabular_soft_bellman"
  if [ "$deep" = ON ]; then
    run "$out/deep_maxinfosac_mjcf" examples/assets/heavy_pendulum.xml "$out/heavy-pendulum-run" 1500
  fi
}
# A prefix without deep: asking for it fails at configure time, naming why.
if [ "$deep" = OFF ] && [ ! -f "$prefix/lib/cmake/maxinfo/maxinfo-deep-targets.cmake" ]; then
  if msg=$(cmake -S examples -B "$build/examples-consumer-nodeep" -DCMAKE_PREFIX_PATH="$(realpath "$prefix")" \
             -DMAXINFO_EXAMPLES_DEEP=ON 2>&1); then
    echo "scripts/consumer.sh: find_package(maxinfo COMPONENTS deep) succeeded on a prefix without deep" >&2
    exit 1
  fi
  grep -q "component 'deep' is not installed" <<< "$msg" ||
    { echo "$msg" >&2; echo "scripts/consumer.sh: no reason given for the missing deep component" >&2; exit 1; }
  echo "-- find_package(maxinfo COMPONENTS deep) on this prefix: refused, naming the component"
  rm -rf "$build/examples-consumer-nodeep"
fi
consume "$build/examples-consumer" ""
if [ $asan = 1 ]; then
  consume "$build/examples-consumer-asan" \
    "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
fi
# The installed Python module (a build with -DMAXINFO_PYTHON=ON), imported from the prefix alone
# with the build tree out of the way: a GP posterior, a policy step, an MDP solve (and deep).
if [ -d "$prefix/lib/python3/dist-packages/maxinfo" ]; then
  echo "-- python3 -c 'import maxinfo' from $prefix/lib/python3/dist-packages"
  site="$(realpath "$prefix")/lib/python3/dist-packages"
  (cd /tmp && PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 \
    MAXINFO_CHECK_DEEP="$deep" /usr/bin/python3 -c '
import os, numpy as np, maxinfo
assert maxinfo.__file__.startswith(os.environ["PYTHONPATH"]), maxinfo.__file__
g = maxinfo.gp.GaussianProcess("rbf", dim=1)
g.add(np.array([[0.5]]), [1.0])
p = maxinfo.bandits.make_policy("eps-maxinfo", 4)
p.observe(p.select(1), 0.5)
m = maxinfo.tabular.MDP(np.full((2, 1, 2), 0.5), np.zeros((2, 1)), 0.9)
assert maxinfo.tabular.soft_value_iteration(m, alpha=0.1)["converged"]
if os.environ["MAXINFO_CHECK_DEEP"] == "ON":
    assert "pendulum-swingup" in maxinfo.deep.list_environments()
print("   maxinfo", maxinfo.__version__, "from", os.path.dirname(maxinfo.__file__))
')
fi
echo "scripts/consumer.sh: every example ran against $prefix"
