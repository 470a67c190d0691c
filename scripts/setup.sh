#!/usr/bin/env bash
# Installs every Debian package the whole toolkit needs (idempotent; as root, no prompts);
# clang and libclang-rt-14-dev are for the fuzz preset (libFuzzer, LeakSanitizer); slurm-wlm and
# munge are the single-node Slurm of scripts/slurm.sh (the cluster tests); pybind11, numpy and
# pytest build and test the Python module (Debian's /usr/bin/python3); EGL, Mesa's GL drivers
# (llvmpipe renders on the CPU) and ffmpeg make `deep eval --video`'s videos; --bench also
# installs the benchmarks' comparison packages.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libeigen3-dev libnlopt-cxx-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libmujoco-dev libqhull-dev
  libtorch-dev libopenblas0-pthread
  gnuplot-nox
  libegl-dev libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri ffmpeg
  clang libclang-rt-14-dev
  slurm-wlm munge
  pybind11-dev python3-pybind11 python3-numpy python3-pytest
)
# `scripts/setup.sh --bench` adds the anchors benchmarks/performance_page.py --run measures
# against (PyTorch-Python, scikit-learn) and what benchmarks/sweeps/sweep_bench.sh uses (bc,
# GNU time).
if [ "${1:-}" = "--bench" ]; then packages+=(python3-torch python3-sklearn bc time); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
