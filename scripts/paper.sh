#!/usr/bin/env bash
# Runs the paper's comparisons (Yang et al. 2018) with `slosh compare` and writes a page that walks
# through its figures: OUT/index.html (default out/paper). Short by default: END=1.4 s (one roll
# period) at the scenes' own l0 (4 mm); the paper's runs are END=6 (hours on two cores).
#   bash scripts/paper.sh                 # END=1.4, JOBS=2, OUT=out/paper, SLOSH=build/slosh
#   END=6 bash scripts/paper.sh           # the paper's length
#   EXTRA="--set resolution.l0=0.008" END=0.5 bash scripts/paper.sh   # a quick look (the baffle
#                                         # needs l0 <= 4 mm: coarser scenes are refused)
# Every scene runs once (into OUT/runs); each comparison reuses those runs. Rerunning the script
# reuses finished runs of unchanged scenes. A run whose simulation fails (the original PPE, Eq. 8,
# blows up early at the adaptive step) is shown up to its failure; the script then goes on and
# exits 3 at the end.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
SLOSH="${SLOSH:-$ROOT/build/slosh}"
OUT="${OUT:-out/paper}"
END="${END:-1.4}"
JOBS="${JOBS:-2}"
read -r -a EXTRA_ARGS <<< "${EXTRA:-}"
[ -x "$SLOSH" ] || { echo "paper.sh: $SLOSH not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
S="$ROOT/scenes"
SETS=(--set "time.end=$END" "${EXTRA_ARGS[@]}")
FAILED=0

# slosh compare; its status 3 (a run's simulation failed, the rest written) is noted, not fatal
compare() {
  local status=0
  "$SLOSH" compare "$@" || status=$?
  if [ "$status" -eq 3 ]; then FAILED=1; elif [ "$status" -ne 0 ]; then exit "$status"; fi
}

# every scene once, side by side
compare "$S/no_baffle.json" "$S/baffle_laminar.json" "$S/baffle_les.json" \
  "$S/baffle_les_original_ppe.json" "$S/baffle_damage.json" --out "$OUT/runs" --jobs "$JOBS" "${SETS[@]}"

# the pairs, each in its own directory; the runs are links to the ones above (reused, not rerun)
compare_pair() {
  local dir="$1" a="$2" b="$3"
  mkdir -p "$OUT/$dir"
  for s in "$a" "$b"; do ln -sfn "../runs/$s" "$OUT/$dir/$s"; done
  compare "$S/$a.json" "$S/$b.json" --out "$OUT/$dir" --jobs "$JOBS" "${SETS[@]}"
}
compare_pair baffle_vs_none no_baffle baffle_laminar
compare_pair laminar_vs_les baffle_laminar baffle_les
compare_pair ppe_eq8_vs_eq34 baffle_les baffle_les_original_ppe
compare_pair intact_vs_breaking baffle_les baffle_damage

figure() {  # title, sentence, directory, media...
  local title="$1" sentence="$2" dir="$3"
  shift 3
  echo "<h2>$title</h2>"
  echo "<p>$sentence <a href=\"$dir/index.html\">All of it</a>.</p>"
  for m in "$@"; do
    [ -e "$OUT/$dir/$m" ] || continue
    case "$m" in
      *.mp4) echo "<video src=\"$dir/$m\" controls muted preload=\"metadata\"></video>" ;;
      *) echo "<img src=\"$dir/$m\" alt=\"$m\">" ;;
    esac
  done
}

{
  cat <<HTML
<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>slosh: the paper's figures</title>
<style>body{font-family:sans-serif;max-width:1300px;margin:1em auto;padding:0 1em;color:#222}
img,video{max-width:100%;display:block;margin:0.5em 0}</style></head>
<body>
<h1>Yang et al. (2018), figure by figure</h1>
<p>Each section reruns one of the paper's comparisons with slosh over $END s of simulated time
(the paper shows 6 s); the numbers of every run are in <a href="runs/index.html">runs</a>.</p>
HTML
  figure "Figs. 4, 5: the baffle bends with the sloshing" \
    "The paper's benchmark: the rubber baffle clamped at the bottom bends with the oil, and the paper finds its tip history close to a sine at the roll period; watch the tip plot against the video." \
    runs/baffle_les video.mp4 plots/tip.png
  figure "Figs. 8, 9: laminar against LES" \
    "The paper finds the laminar (MPS-VL) and LES tip curves almost on top of each other, differing only at the crests and troughs, and both wave heights periodic; look at the crests of the two lines." \
    laminar_vs_les plots/tip.png plots/wave.png video.mp4
  figure "Figs. 10, 11: with and without the baffle" \
    "The paper finds the same sloshing period with and without the baffle and a baffle that damps the sloshing (lower waves at the wall); compare the two wave lines' heights and spacing." \
    baffle_vs_none plots/wave.png plots/pressure.png video.mp4
  figure "Figs. 12, 13: the original PPE (Eq. 8) against the improved one (Eq. 34)" \
    "The paper's original pressure source (Eq. 8) gives a wall pressure that oscillates strongly, its improved source (Eq. 34) one within an acceptable range; compare the spread of the two pressure lines." \
    ppe_eq8_vs_eq34 plots/pressure.png video.mp4
  figure "Fig. 14: a soft baffle breaks" \
    "With E = 5.0e5 Pa (eight times softer) and bonds that break at 5 % strain, the paper's baffle is damaged at its bottom, near the clamp where bending strains are largest, and collapses; the broken bonds are marked in the video." \
    intact_vs_breaking video.mp4 plots/tip.png
  echo "</body></html>"
} > "$OUT/index.html"
echo "paper.sh: wrote $OUT/index.html"
if [ "$FAILED" -ne 0 ]; then
  echo "paper.sh: a run failed (its run.log in $OUT/runs says when and why)" >&2
  exit 3
fi
