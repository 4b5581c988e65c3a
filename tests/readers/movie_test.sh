#!/bin/bash
# The movie of a run with frames (figures/movie.sh): tests/readers/movie_test.sh VIBROCHUTE RUN.h5 WORK_DIR
# ffprobe (Debian's ffmpeg) must count one video frame per run frame in the MP4, H.264 in yuv420p at
# 25 frames/s, and the four-phase figure must be a PNG.
set -euo pipefail
bin=$1 run=$2 work=$3
here=$(cd "$(dirname "$0")/../.." && pwd)
command -v ffprobe > /dev/null || { echo "error: ffprobe is missing: install ffmpeg (make deps)"; exit 1; }
rm -rf "$work"; mkdir -p "$work"
"$here/figures/movie.sh" "$bin" "$run" "$work/movie" "$work/draw"
frames=$(/usr/bin/python3 -c "import h5py, sys; print(h5py.File(sys.argv[1])['/frames'].attrs['count'])" "$run")
read -r codec pix rate counted < <(ffprobe -v error -select_streams v:0 -count_frames \
  -show_entries stream=codec_name,pix_fmt,r_frame_rate,nb_read_frames -of csv=p=0 "$work/movie.mp4" | tr ',' ' ')
echo "run frames: $frames; ffprobe: $counted frames, $codec $pix at $rate/s, $(stat -c %s "$work/movie.mp4") bytes"
status=0
[ "$counted" = "$frames" ] || { echo "FAIL: $counted video frames for $frames run frames"; status=1; }
[ "$codec $pix $rate" = "h264 yuv420p 25/1" ] || { echo "FAIL: expected h264 yuv420p 25/1, got $codec $pix $rate"; status=1; }
/usr/bin/python3 -c "import sys; sys.exit(open(sys.argv[1], 'rb').read(8) != b'\x89PNG\r\n\x1a\n')" "$work/movie-phases.png" \
  || { echo "FAIL: no four-phase figure"; status=1; }
[ $status = 0 ] && echo "the movie has one frame per run frame"
exit $status
