#!/usr/bin/env bash
# The README's test command: set up, build (ci preset: warnings as errors) and run every CI test label.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset ci > /dev/null
cmake --build --preset ci
ctest --test-dir build/ci -L 'unit|theory|deep' --output-on-failure --timeout 900 "$@"
