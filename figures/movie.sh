#!/bin/bash
# A movie of a run with frames: figures/movie.sh VIBROCHUTE RUN.h5 OUT_STEM [WORK_DIR]
#   OUT_STEM.mp4         the side view of a slice (figures/movie.gp), one frame per run frame, 25/s
#   OUT_STEM-phases.png  four snapshots of the last whole vibration cycle (figures/phases.gp; .pdf too),
#                        when the frames resolve the cycle (vibrated run, frames.interval dividing it)
# The frames go through `export-frames --format table` and gnuplot's pngcairo, then ffmpeg (libx264,
# yuv420p, so that browsers and players open it). FPS (default 25) and SLICE (d, default 3) from the
# environment. Products are written as .partial and renamed.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 VIBROCHUTE RUN.h5 OUT_STEM [WORK_DIR]" >&2; exit 2; }
bin=$1 run=$2 out=$(realpath -m "$3") work=$(realpath -m "${4:-$3.work}")
fps=${FPS:-25} slice=${SLICE:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
for tool in gnuplot ffmpeg; do
  command -v $tool > /dev/null || { echo "error: $tool is missing (make deps installs it)" >&2; exit 2; }
done
rm -rf "$work"
mkdir -p "$work/png" "$(dirname "$out")"
"$bin" export-frames "$run" --format table --out "$work/frames"
label="$(basename "$run") · vibrochute $("$bin" --version 2>/dev/null | awk '{print $NF, $(NF-1)}' | tr -d '()')"
start=$(date +%s)
(cd "$here" && gnuplot -e "frames='$work/frames'; png='$work/png'; slice=$slice; label='$label'" figures/movie.gp)
frames=$(ls "$work/png" | wc -l)
ffmpeg -y -loglevel error -framerate "$fps" -i "$work/png/frame-%05d.png" -c:v libx264 -pix_fmt yuv420p \
  -crf 20 -movflags +faststart -f mp4 "$out.mp4.partial"
mv "$out.mp4.partial" "$out.mp4"
echo "[movie] $out.mp4: $frames frames at $fps/s, drawn in $(( $(date +%s) - start )) s"
if grep -q '^frames_per_cycle = \([4-9]\|[1-9][0-9]\)' "$work/frames/frames.gp"; then
  (cd "$here" && gnuplot -e "frames='$work/frames'; out='$out-phases.partial'; slice=$slice; label='$label'" figures/phases.gp)
  mv "$out-phases.partial.png" "$out-phases.png"
  mv "$out-phases.partial.pdf" "$out-phases.pdf"
  echo "[movie] $out-phases.png: four phases of one cycle"
fi
