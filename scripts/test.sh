#!/usr/bin/env bash
# Fresh Debian 12: install the packages, build, and run the test suite without the long
# validation studies (those: `ctest --test-dir build -L validation`).
set -euo pipefail

cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build -LE validation --output-on-failure -j2 "$@"
