#!/usr/bin/env bash
# The AddressSanitizer + UndefinedBehaviorSanitizer build (clang, without the renderer) and its
# run of the unit and app tests (ctest labels unit and app; the physics and validation studies are
# too slow under the sanitizers), then the two libFuzzer targets for FUZZ_SECONDS each (default 60),
# seeded from tests/fuzz/*_corpus and scenes/. New inputs the fuzzers find go to a temporary
# directory; a crash leaves its input in the current directory (crash-*) and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${SANITIZE_BUILD_DIR:-build-sanitize}"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
CXX_CLANG="${CXX_CLANG:-clang++-14}"

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1: the sanitizers' usual level, and a far shorter build than -O3
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER="$CXX_CLANG" \
  -DSLOSH_SANITIZE=ON -DSLOSH_FUZZ=ON -DSLOSH_WITH_RENDER=OFF "${launcher[@]}"
cmake --build "$BUILD" -j2 --target slosh slosh_unit_tests slosh_app_tests slosh_fuzz_scene \
  slosh_fuzz_checkpoint

export OMP_NUM_THREADS=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# the three tests of compare's video and plots need the renderer, which this build leaves out
ctest --test-dir "$BUILD" -L '^(unit|app)$' --output-on-failure -j2 \
  -E 'CompareSweep\.(CompareWritesEveryFileAndReusesFinishedRuns|SweepAndItsEmittedCommandsGiveTheSameSummary)|HtmlPage\.RunAndComparePagesLoadInAHeadlessBrowser'

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scene" "$work/checkpoint"
fuzz_flags=(-max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
"$BUILD/slosh_fuzz_scene" "${fuzz_flags[@]}" -dict=tests/fuzz/scene.dict "$work/scene" \
  tests/fuzz/scene_corpus scenes
SLOSH_FUZZ_SEED_DIR="$work/checkpoint" "$BUILD/slosh_fuzz_checkpoint" "${fuzz_flags[@]}" \
  "$work/checkpoint" tests/fuzz/checkpoint_corpus
