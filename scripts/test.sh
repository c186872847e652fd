#!/usr/bin/env bash
# Fresh Debian 12: install the packages, build, and run the test suite without the long
# validation studies (those: `ctest --test-dir build -L validation`).
set -euo pipefail

cd "$(dirname "$0")/.."
BUILD="${BUILD_DIR:-build}"   # build directory (override with BUILD_DIR=...)
# and the browser of the index.html test (tests/app/test_html_page.cpp skips without it)
bash scripts/install-deps.sh chromium
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DSLOSH_WERROR=ON
cmake --build "$BUILD" -j2
# two tests at a time, one OpenMP thread each: more threads than cores make OpenMP spin-wait
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
ctest --test-dir "$BUILD" -LE validation --output-on-failure -j2 "$@"
