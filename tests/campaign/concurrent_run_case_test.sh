#!/usr/bin/env bash
# Two `campaign run-case` of one case at once (two makes over one tier): the second waits for the first
# ([wait]) and then skips the finished case ([skip]); the case is run once, its run file complete and
# readable. Then a holder killed mid-run: the waiting one takes the case over (flock dies with its holder)
# and finishes it. About 30 s: the smoke tier on 300 grains, then the quick tier on 1000.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 VIBROCHUTE SOURCE_DIR WORK_DIR"; exit 2; }
bin=$(readlink -f "$1") src=$(readlink -f "$2") work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
cat > one.toml <<TOML
figure = "concurrent-test"
description = "one case, run twice at once"
scene = "$src/campaigns/scenes/paper.toml"

[[series]]
name = "one"
set = { "gravity.angle" = 26.0, "grains.count" = GRAINS, "base.bed_count" = 250 }
TOML
# Plans a manifest and pours its base (what make's base rule does).
plan() {
  "$bin" campaign plan "$1" --tier "$2" --tiers "$src/campaigns/tiers.toml" --makefile plan.mk >/dev/null
  for b in runs/bases/*.toml; do
    [ -f "${b%.toml}.h5" ] || "$bin" base "$b" --set run.progress=off --out "${b%.toml}.h5" >/dev/null
  done
}
case_dir() { "$bin" campaign list "$1" --tier "$2" --tiers "$src/campaigns/tiers.toml" | awk '/^[0-9a-f]+ /{print $3; exit}'; }

# 1. Both at once: one runs, one waits and skips.
sed 's/GRAINS/300/' one.toml > a.toml
plan a.toml smoke
dir=$(case_dir a.toml smoke)
[ -f "$dir/case.toml" ] || fail "no planned case in '$dir'"
"$bin" campaign run-case "$dir" > first.log 2>&1 &
first=$!
for _ in $(seq 100); do [ -f "$dir/running.pid" ] && break; sleep 0.05; done
"$bin" campaign run-case "$dir" > second.log 2>&1 || fail "the second run-case failed: $(cat second.log)"
wait "$first" || fail "the first run-case failed: $(cat first.log)"
grep -q '^\[start\]' first.log || fail "the first did not run the case: $(cat first.log)"
grep -q '^\[wait\]' second.log || fail "the second did not wait for the first: $(cat second.log)"
grep -q '^\[skip\]' second.log || fail "the second did not skip the finished case: $(cat second.log)"
grep -q '^\[start\]' second.log && fail "the case ran twice: $(cat second.log)"
/usr/bin/python3 -c "import h5py, sys; f = h5py.File(sys.argv[1]); assert f.attrs['cpu_seconds'] > 0" "$dir/run.h5" ||
  fail "the run file is not readable"

# 2. The holder killed: the waiting one takes over and finishes the case.
sed 's/GRAINS/1000/' one.toml > b.toml
plan b.toml quick  # 70 time units: long enough to be killed mid-way
dir=$(case_dir b.toml quick)
"$bin" campaign run-case "$dir" > holder.log 2>&1 &
holder=$!
for _ in $(seq 200); do [ -f "$dir/running.pid" ] && break; sleep 0.05; done
"$bin" campaign run-case "$dir" > taker.log 2>&1 &
taker=$!
for _ in $(seq 200); do grep -q '^\[wait\]' taker.log && break; sleep 0.05; done
grep -q '^\[wait\]' taker.log || fail "the taker did not wait: $(cat taker.log)"
kill -KILL "$holder"; wait "$holder" 2>/dev/null || true
wait "$taker" || fail "the taker failed after the holder died: $(cat taker.log)"
grep -q '^\[start\]' taker.log || fail "the taker did not run the case: $(cat taker.log)"
[ -f "$dir/run.h5" ] || fail "no run file after the takeover"
echo "campaign.concurrent_run_case: the second waited and skipped; after a kill the waiting one finished the case"
