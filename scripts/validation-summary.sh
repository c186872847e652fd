#!/usr/bin/env bash
# The summary table of VALIDATION.md and README.md ("Status"), made by running the tests that
# measure each case of ../shared/VALIDATION.md: each reports its figure through
# tests/validation_report.h into one file, and this script turns the lines into the table.
# Runs the physics and unit tests of cases 1 and 4-8 and the `validation` label (2, 3, 9-13);
# about 80 min on two cores (the spacing test's 2 mm run alone takes about 70). Case 10's test
# covers the spacing at 4 and 2 mm; the time step and the finer spacings are VALIDATION.md's study.
#   bash scripts/validation-summary.sh [BUILD_DIR]     (default: build; BUILD_DIR must be built)
#   JOBS=N   tests at a time (default 2)
#   FAST=1   only the short tests, the table printed and not written (a check of this script)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
JOBS="${JOBS:-2}"
[ -d "$BUILD" ] || { echo "validation-summary: no build folder $BUILD (cmake --build first)" >&2; exit 2; }
report="$(mktemp)"
trap 'rm -f "$report"' EXIT

fast='Hydrostatic\.Pressure|FreeDecay\.|BaffleVibration|BaffleStatics|RigidRotationGivesNoStress|GrayMonaghanSwift|PulledBar'
export SLOSH_VALIDATION_REPORT="$report" OMP_NUM_THREADS=1
status=0
ctest --test-dir "$BUILD" -R "$fast" -LE validation -j "$JOBS" --output-on-failure || status=1
[ -n "${FAST:-}" ] || ctest --test-dir "$BUILD" -L validation -j "$JOBS" --output-on-failure || status=1

# case number, then "reference; tolerance" as ../shared/VALIDATION.md states it
references=(
  "1|still tank|rho g (h - y), 1034.5 Pa at the bottom; 2 %"
  "2|dam break|interFoam VOF front, instant release; 6 % up to t* = 2.5"
  "3|free decay|T1 = 1.2107 s; 2 %"
  "4|dry baffle|f1 = 13.57 Hz (plane strain, E = 4 MPa), 16.62 Hz (6 MPa); 5 %"
  "5|static deflection|4.83 mm per 100 Pa; 5 %"
  "6|rigid rotation|elastic forces at round-off after 30 degrees"
  "7|Gray's plate|T = 0.2541 s; 3 %"
  "8|bond breaking|first break at strain 0.05; 2 %"
  "9|coupled benchmark|tip peak within 2 % of 0.714 Hz, amplitude of order 10 mm, mean near 0"
  "10|convergence|< 5 % in dt and in l0 (amplitude at the roll's frequency, means over 2.8-20 s)"
  "11|baffle or none|lower right-wall wave with the baffle"
  "12|Eq. 8 or Eq. 34|Eq. 34 lowers the wall-pressure noise; the ratio"
  "13|damage|first break within the bottom two rows, then collapse"
)

table="$(
  echo "| case (../shared/VALIDATION.md) | reference, tolerance | slosh today | holds |"
  echo "|---|---|---|---|"
  for row in "${references[@]}"; do
    IFS='|' read -r n name ref <<< "$row"
    measured="$(awk -F'\t' -v n="$n" '$1 == n { printf "%s%s", (k++ ? "; " : ""), $3 }' "$report")"
    holds="$(awk -F'\t' -v n="$n" '$1 == n { seen = 1; if ($2 != "yes") bad = 1 }
                                   END { print seen ? (bad ? "no" : "yes") : "" }' "$report")"
    if [ -z "$holds" ]; then
      if [ "$n" = 10 ]; then
        measured="its test did not report; the study: VALIDATION.md, convergence"; holds="-"
      else
        measured="not measured (its test did not report)"; holds="no"
      fi
    fi
    echo "| $n $name | $ref | $measured | $holds |"
  done
)"
echo "$table"
[ -z "${FAST:-}" ] || exit "$status"

# replace the marked table in each file
source scripts/replace-marked.sh
for file in VALIDATION.md README.md; do
  replace_marked "$file" '<!-- summary:begin (scripts/validation-summary.sh) -->' \
    '<!-- summary:end -->' "$table"
done
exit "$status"
