#!/usr/bin/env bash
# Builds the Debian package of a configured and built build folder (cpack -G DEB,
# cmake/Package.cmake) and checks it as a user would get it: its size, that it holds the CLI,
# the headers and the CMake package, that dpkg-shlibdeps filled in the runtime libraries, and,
# unpacked into a scratch root (no dpkg -i: nothing on this machine changes), that its maxinfo
# runs a bandit and that examples/ build and run against it (scripts/consumer.sh --installed).
# Usage: bash scripts/package.sh BUILD_DIR [MAX_MB]   (MAX_MB: the size limit, default 20)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: bash scripts/package.sh BUILD_DIR [MAX_MB]" >&2; exit 2; }
build="$1" max_mb="${2:-20}"
out="$build/package"
rm -rf "$out"
mkdir -p "$out"
(cd "$build" && cpack -G DEB -B "$(realpath package)" > /dev/null)
deb=$(ls "$out"/maxinfo_*.deb)
bytes=$(stat -c %s "$deb")
echo "-- $deb: $((bytes / 1024)) KiB"
if [ "$bytes" -gt $((max_mb * 1024 * 1024)) ]; then
  echo "scripts/package.sh: the package is over $max_mb MB" >&2
  exit 1
fi
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/maxinfo ./usr/lib/cmake/maxinfo/maxinfoConfig.cmake \
         ./usr/lib/cmake/maxinfo/maxinfoConfigVersion.cmake ./usr/lib/libmaxinfo_core.a \
         ./usr/include/maxinfo/bandits/policy.hpp ./usr/include/maxinfo/gp/gaussian_process.hpp \
         ./usr/include/maxinfo/tabular/soft_bellman.hpp; do
  grep -q " $f\$" <<< "$contents" || { echo "scripts/package.sh: $f is not in the package" >&2; exit 1; }
done
depends=$(dpkg-deb -f "$deb" Depends)
echo "-- Depends: $depends"
for d in libyaml-cpp0.7 libstdc++6 libeigen3-dev libnlopt-cxx-dev; do
  grep -q "$d" <<< "$depends" || { echo "scripts/package.sh: Depends lacks $d" >&2; exit 1; }
done
root="$out/root"
dpkg-deb -x "$deb" "$root"
echo "-- $root/usr/bin/maxinfo bandit"
"$root/usr/bin/maxinfo" --version
"$root/usr/bin/maxinfo" bandit --quiet -T 30 -R 2 --policies eps-maxinfo,gp-ucb --out "$out/bandit-run"
[ -s "$out/bandit-run/steps.csv" ] || { echo "scripts/package.sh: no steps.csv" >&2; exit 1; }
bash scripts/consumer.sh "$out" "$root/usr" --installed
echo "scripts/package.sh: $deb checked"
