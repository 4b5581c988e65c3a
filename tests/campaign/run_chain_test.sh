#!/usr/bin/env bash
# Chains under make (campaign/plan.hpp): the campaign of tests/campaign/chain.toml (a fixed-base case,
# then 26 deg, A = 0.1 d at f = 1, 2, 3 f_g in order of S) at the smoke tier, from scratch in WORK:
#   - a link whose run fails (a guard set on f = 2, which is no part of its identity) stops only the
#     links after it: the fixed base and f = 1 finish, f = 3 waits; `campaign status` says so;
#   - the guard lifted, make reruns the failed link and the one after it, nothing else;
#   - every link started from its predecessor's final state (from, from_digest);
#   - a predecessor whose final state changed makes its successor stale: make reruns that one link,
#     whose own result is unchanged, so the links after it are not run again;
#   - the chained campaign's ids differ from the unchained one's, but for the fixed base.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 VIBROCHUTE SOURCE_DIR WORK_DIR"; exit 2; }
bin=$(readlink -f "$1") src=$(readlink -f "$2") work=$3
unset MAKEFLAGS MFLAGS MAKELEVEL
rm -rf "$work" && mkdir -p "$work/build/plan"
cd "$work"
tiers=$src/campaigns/tiers.toml
fail() { echo "FAIL: $*"; exit 1; }

# The same campaign with a guard that trips on the f = 2 link at its first check (speed > 0.01).
sed -e "s|^scene = .*|scene = \"$src/campaigns/scenes/paper.toml\"|" \
    -e 's|grid = { "vibration.frequency" = \[1.0, 2.0, 3.0\] }|grid = { "vibration.frequency" = [1.0, 3.0] }|' \
    "$src/tests/campaign/chain.toml" > failing.toml
cat >> failing.toml <<'TOML'

[[series]]
name = "failing"
set = { "gravity.angle" = 26.0, "grains.count" = 300, "base.bed_count" = 250, "vibration.amplitude" = 0.1, "vibration.frequency" = 2.0, "guard.max_speed" = 0.01 }
TOML
manifest=$src/tests/campaign/chain.toml
plan() { "$bin" campaign plan "$1" --tier smoke --tiers "$tiers" --makefile build/plan/chain-test.smoke.mk; }
list() { "$bin" campaign list "$1" --tier smoke --tiers "$tiers"; }
ids_of() { grep -E '^[0-9a-f]{16} ' | awk "{print \$$1}"; }  # mawk knows no {16}
targets() { list "$1" | ids_of 3 | sed 's|$|/run.h5|'; }
domake() { make --no-print-directory -j 2 -f "$src/campaigns/campaign.mk" FIGS=chain-test FIDELITY=smoke VIBROCHUTE="$bin" "$@"; }

list "$manifest" > ids.txt
list failing.toml > ids_failing.txt
[ "$(ids_of 1 <ids.txt | wc -l)" -eq 4 ] || fail "expected 4 cases: $(cat ids.txt)"
diff <(ids_of 1 <ids.txt | sort) <(ids_of 1 <ids_failing.txt | sort) ||
  fail "a guard key changed a link's id"
chain=$(awk '/^chain 1:/ {$1 = $2 = ""; print}' ids.txt)
read -r fixed f1 f2 f3 <<<"$chain"
[ -n "$f3" ] || fail "expected one chain of four: $(cat ids.txt)"
grep -q "^$fixed .* fixed$" ids.txt || fail "the chain should start from the fixed base: $(cat ids.txt)"
for f in 1 2 3; do
  v=f$f
  grep -q "^${!v} .*vibration.frequency=$f.0" ids.txt || fail "link $f is not f = $f in order of S: $(cat ids.txt)"
done
d=runs/smoke

# ---- A failed link stops only what follows it.
plan failing.toml
if domake $(targets failing.toml) > make1.log 2>&1; then fail "the failing link did not fail"; fi
[ -e $d/$fixed/run.h5 ] && [ -e $d/$f1/run.h5 ] || fail "the links before the failure did not finish: $(tail make1.log)"
[ -e $d/$f2/failed.log ] && [ ! -e $d/$f2/run.h5 ] || fail "f = 2 should have failed"
[ ! -e $d/$f3/run.h5 ] || fail "f = 3 ran after its failed predecessor"
grep -q "guard 'speed'" $d/$f2/failed.log || fail "f = 2 failed for another reason: $(cat $d/$f2/failed.log)"
status=$("$bin" campaign status failing.toml --tier smoke --tiers "$tiers" | grep '^chain-test ')
echo "status: $status"
read -r _ _ done _ running failed missing stale waiting _ <<<"$status"
[ "$done $running $failed $missing $stale $waiting" = "2 0 1 0 0 1" ] || fail "status: $status"
echo "$status" | grep -q "1, longest left" || fail "status should count one chain: $status"

# ---- The guard lifted: only the failed link and the one after it run.
plan "$manifest"
domake $(targets "$manifest") > make2.log 2>&1 || fail "second make: $(tail make2.log)"
started=$(grep -c '^\[start\]' make2.log || true)
[ "$started" -eq 2 ] || fail "$started cases ran, expected 2 (f = 2 and f = 3): $(grep '^\[' make2.log)"
grep -q "^\[start\].*($d/$f2)" make2.log && grep -q "^\[start\].*($d/$f3)" make2.log ||
  fail "not f = 2 and 3 rerun: $(grep '^\[' make2.log)"
for f in 1 2 3; do
  v=f$f; p=$([ $f -eq 1 ] && echo $fixed || { w=f$((f - 1)); echo ${!w}; })
  /usr/bin/python3 - "$d/${!v}/run.h5" "$d/$p/run.h5" <<'PY' || fail "link f = $f did not start from $p"
import sys, h5py
run, pred = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
assert run.attrs["from"] == sys.argv[2], (run.attrs["from"], sys.argv[2])
assert run.attrs["from_digest"] == pred["/final"].attrs["digest"]
assert run.attrs["from_identity"] == pred.attrs["identity"]
PY
done
domake $(targets "$manifest") > make3.log 2>&1 || fail "third make"
! grep -q '^\[start\]' make3.log || fail "an up-to-date chain ran again: $(grep '^\[' make3.log)"

# ---- A predecessor with another final state: its successor is stale and reruns, alone.
/usr/bin/python3 - "$d/$f1/run.h5" <<'PY'
import sys, h5py
h5py.File(sys.argv[1], "r+")["/final"].attrs["digest"] = "0123456789abcdef"
PY
touch $d/$f1/run.h5
"$bin" campaign list "$manifest" --tier smoke --tiers "$tiers" | grep -q "^$f2  stale " || fail "f = 2 is not stale"
domake $(targets "$manifest") > make4.log 2>&1 || fail "fourth make: $(tail make4.log)"
grep -q "^\[stale\] .* its predecessor $d/$f1/run.h5 " make4.log && grep -q "^\[start\].*($d/$f2)" make4.log || fail "f = 2 not rerun as stale: $(grep '^\[' make4.log)"
started=$(grep -c '^\[start\]' make4.log || true)
[ "$started" -eq 1 ] || fail "$started cases ran, expected f = 2 alone: $(grep '^\[' make4.log)"
[ -e $d/$f2/run.stale.h5 ] || fail "the stale result was not kept aside"
cmp <(h5dump -d /final/position $d/$f2/run.h5 | tail -n +3) <(h5dump -d /final/position $d/$f2/run.stale.h5 | tail -n +3) >/dev/null ||
  fail "the rerun link should be the same (its predecessor's state did not change, only its digest)"

# ---- Unchained, only the fixed base is the same case.
cold=$("$bin" campaign list "$manifest" --tier smoke --tiers "$tiers" --chain off | ids_of 1)
[ "$(wc -w <<<"$cold")" -eq 4 ] || fail "unchained: $cold"
for id in $cold; do
  if [ "$id" = "$fixed" ]; then continue; fi
  ! grep -q "^$id " ids.txt || fail "a cold case has a chained case's id: $id"
done
echo "chains under make: failure, rerun, staleness and identities as expected"
