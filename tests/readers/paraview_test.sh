#!/bin/bash
# ParaView opens the frames' XDMF sidecar: tests/readers/paraview_test.sh RUN.h5
# Runs paraview_reads_frames.py in Debian's pvpython (packages paraview, python3-paraview). Without
# pvpython the test fails, unless the user opted out of ParaView (make deps/test NO_PARAVIEW=1, which
# sets VIBROCHUTE_NO_PARAVIEW): then it is skipped (exit 77), saying so.
set -uo pipefail
run=$1
here=$(cd "$(dirname "$0")" && pwd)
xdmf="${run%.*}.xdmf"
pvpython=${PVPYTHON:-pvpython}  # another ParaView's, or (to see the skip) one that is not there
if ! command -v "$pvpython" > /dev/null; then
  if [ -n "${VIBROCHUTE_NO_PARAVIEW:-}" ]; then
    echo "skipped: no pvpython, and ParaView was opted out (NO_PARAVIEW=1): the XDMF sidecar is not checked"
    exit 77
  fi
  echo "error: pvpython is missing: install paraview python3-paraview (make deps), or opt out with NO_PARAVIEW=1"
  exit 1
fi
[ -f "$xdmf" ] || { echo "FAIL: no sidecar $xdmf next to $run"; exit 1; }
# Offscreen: no display is needed to read data.
exec timeout 600 "$pvpython" --force-offscreen-rendering "$here/paraview_reads_frames.py" "$run" "$xdmf"
