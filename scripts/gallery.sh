#!/usr/bin/env bash
# The README's gallery: runs scripts/paper.sh (its comparisons, under nice) and copies from each
# comparison into media/ a still of its grid video at an instant that shows the difference
# (<comparison>.png), one overlaid probe plot (<comparison>_<probe>.png) and the grid video scaled
# down (<comparison>.mp4, at half speed). media/README.md says what each file shows.
#   bash scripts/gallery.sh            # END=2.8, JOBS=1, OUT=out/paper, MEDIA=media
# The runs of paper.sh are reused when they are finished and unchanged, so a rerun after a change
# of the instants below only redraws the media.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
export END="${END:-2.8}" JOBS="${JOBS:-1}" OUT="${OUT:-out/paper}"
MEDIA="${MEDIA:-media}"
mkdir -p "$MEDIA"
command -v ffmpeg > /dev/null || { echo "gallery.sh: ffmpeg not installed (scripts/install-deps.sh)" >&2; exit 2; }
nice -n 10 bash scripts/paper.sh || [ $? -eq 3 ]   # 3: a run failed, shown up to its failure

# comparison, probe plot, still at t (s); the stills are frames of the grid video (its clock)
while read -r cmp plot t; do
  video="$OUT/$cmp/video.mp4"
  [ -f "$video" ] || { echo "gallery.sh: no $video (see $OUT/$cmp/index.html)" >&2; exit 3; }
  ffmpeg -nostdin -v error -y -ss "$t" -i "$video" -frames:v 1 -vf "scale=1280:-2" "$MEDIA/$cmp.png"
  cp "$OUT/$cmp/plots/$plot.png" "$MEDIA/${cmp}_$plot.png"
  # at half speed (15 frames a simulated second: each frame once), 960 px wide so the titles read
  ffmpeg -nostdin -v error -y -i "$video" -vf "setpts=2*PTS,scale=960:-2" -r 15 -c:v libx264 \
    -preset slow -crf 30 -pix_fmt yuv420p -an -movflags +faststart "$MEDIA/$cmp.mp4"
done <<'EOF'
baffle_vs_none wave 2.40
laminar_vs_les tip 2.40
ppe_eq8_vs_eq34 pressure 1.00
intact_vs_breaking tip 0.50
EOF
du -sh "$MEDIA"
