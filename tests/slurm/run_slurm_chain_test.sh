#!/usr/bin/env bash
# Chains on a real Slurm (campaign/slurm.hpp, SlurmStage): the campaign of tests/campaign/chain.toml (the
# fixed base, then 26 deg, A = 0.1 d at f = 1, 2, 3 f_g) at the smoke tier on a one-node cluster of this
# machine (tests/slurm/local_cluster.sh), one chain, so four arrays, each task after the same task of
# the array before (--dependency=aftercorr):
#   - submitted with a guard that trips on the f = 2 link (guard keys are no part of a case's id): the
#     fixed base and f = 1 finish, f = 2 fails, and Slurm never starts f = 3 (its dependency can never
#     be satisfied: --kill-on-invalid-dep cancels it);
#   - every finished link started from its predecessor's final state, so after that state existed;
#   - resubmitted without the guard: the two finished links skip at once, f = 2 and f = 3 run; a third
#     submission finds nothing to run;
#   - every product equals, bit for bit, the product of the same chain made locally by make.
#
# Usage: tests/slurm/run_slurm_chain_test.sh VIBROCHUTE SOURCE_DIR WORK_DIR
# Exit 0 passed, 1 failed, 77 skipped (CTest SKIP_RETURN_CODE): the packages are missing, or not root.
set -euo pipefail
readonly SKIP=77 BOUND=240
[ $# -eq 3 ] || { echo "usage: $0 VIBROCHUTE SOURCE_DIR WORK_DIR"; exit 2; }
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
work=$3
export PATH="$PATH:/usr/sbin:/sbin"
unset MAKEFLAGS MFLAGS MAKELEVEL

skip() { echo "SKIPPED: $*"; exit $SKIP; }
missing=
for p in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo flock; do
  command -v "$p" >/dev/null || missing="$missing $p"
done
[ -z "$missing" ] || skip "no$missing on PATH: install Debian's slurm-wlm and munge (make deps does)"
[ "$(id -u)" -eq 0 ] || skip "needs root: munged and slurmd run as root here and slurmd starts the jobs"

t0=$(date +%s)
say() { echo "[$(($(date +%s) - t0)) s] $*"; }
manifest=$src/tests/campaign/chain.toml
tiers=$src/campaigns/tiers.toml
rm -rf "$work"
mkdir -p "$work/cluster" "$work/local/build/plan"
source "$src/tests/slurm/local_cluster.sh"
state=$(mktemp -d /tmp/vibrochute-slurm.XXXXXX)

show_logs() {
  for f in "$state"/log/slurmctld.log "$work"/cluster/runs/slurm/*/logs/* "$work"/local.log "$work"/submit*.log; do
    [ -f "$f" ] || continue
    echo "---- $f (last lines)"
    tail -n 25 "$f"
  done
}
fail() {
  echo "FAIL: $*"
  show_logs
  exit 1
}
teardown() {
  local rc=$?
  set +e
  cluster_stop "$state"
  rm -rf "$state"
  say "cluster stopped"
  exit $rc
}
trap teardown EXIT
trap 'exit 1' INT TERM
wait_for() {
  local what=$1
  shift
  local deadline=$(($(date +%s) + BOUND))
  until "$@"; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "waited ${BOUND} s for $what"
    sleep 0.5
  done
}
ids_of() { grep -E '^[0-9a-f]{16} ' | awk "{print \$$1}"; }

# ---- The reference: the same chain made locally by the campaign makefile.
(
  cd "$work/local"
  "$bin" campaign plan "$manifest" --tier smoke --tiers "$tiers" --makefile build/plan/chain-test.smoke.mk
  make --no-print-directory -j 2 -f "$src/campaigns/campaign.mk" FIGS=chain-test FIDELITY=smoke VIBROCHUTE="$bin" \
    $("$bin" campaign list "$manifest" --tier smoke --tiers "$tiers" | ids_of 3 | sed 's|$|/run.h5|')
) >"$work/local.log" 2>&1 || fail "the local make failed"
say "local chain made"

cluster_start "$state" || fail "the cluster did not start"
say "cluster up: node $(sinfo -h -N -o %N), SLURM_CONF=$SLURM_CONF"
cd "$work/cluster"
# The same campaign with a guard that trips on the f = 2 link at its first check (speed > 0.01).
sed -e "s|^scene = .*|scene = \"$src/campaigns/scenes/paper.toml\"|" \
    -e 's|grid = { "vibration.frequency" = \[1.0, 2.0, 3.0\] }|grid = { "vibration.frequency" = [1.0, 3.0] }|' \
    "$manifest" > failing.toml
cat >> failing.toml <<'TOML'

[[series]]
name = "failing"
set = { "gravity.angle" = 26.0, "grains.count" = 300, "base.bed_count" = 250, "vibration.amplitude" = 0.1, "vibration.frequency" = 2.0, "guard.max_speed" = 0.01 }
TOML
read -r fixed f1 f2 f3 < <("$bin" campaign list "$manifest" --tier smoke --tiers "$tiers" | awk '/^chain 1:/ {$1 = $2 = ""; print}')
[ -n "$f3" ] || fail "expected one chain of four"
d=runs/smoke
submit() {
  "$bin" campaign slurm "$1" --tier smoke --tiers "$tiers" --partition vibrotest --submit
}
all_done() { [ -z "$(squeue -h 2>/dev/null)" ]; }

jobs=$(submit failing.toml 2>"$work/submit1.log") || fail "campaign slurm --submit: $(cat "$work/submit1.log")"
cat "$work/submit1.log"
out=runs/slurm/chain-test.smoke
read -r j1 j2 j3 j4 <<<"$jobs"
[ -n "$j4" ] || fail "expected four arrays, got '$jobs'"
for k in 2 3 4; do
  [ -e "$out/array-$k.sbatch" ] || fail "no $out/array-$k.sbatch"
  grep -q '^#SBATCH --kill-on-invalid-dep=yes$' "$out/array-$k.sbatch" || fail "array-$k without --kill-on-invalid-dep"
done
scontrol show job "$j2" | grep -q "Dependency=aftercorr:${j1}" || fail "array $j2 does not depend on $j1: $(scontrol show job "$j2" | grep -o 'Dependency=[^ ]*')"
say "submitted arrays $jobs"
wait_for "the arrays to end" all_done
[ -e $d/$fixed/run.h5 ] && [ -e $d/$f1/run.h5 ] || fail "the links before the failure did not finish"
[ -e $d/$f2/failed.log ] && [ ! -e $d/$f2/run.h5 ] || fail "f = 2 should have failed"
[ ! -e $d/$f3/run.h5 ] && [ ! -e "$out/logs/${j4}_1.log" ] || fail "f = 3 ran after its failed predecessor"
say "f = 2 failed, f = 3 never started: $(scontrol show job "$j4" 2>/dev/null | grep -o 'JobState=[A-Z]*' || echo 'job gone')"

jobs2=$(submit "$manifest" 2>"$work/submit2.log") || fail "resubmission: $(cat "$work/submit2.log")"
cat "$work/submit2.log"
grep -q '4 cases, 2 finished, 2 to run' "$work/submit2.log" || fail "the resubmission should run 2 cases"
read -r k1 k2 k3 k4 <<<"$jobs2"
wait_for "the resubmitted arrays to end" all_done
for j in $k1 $k2; do grep -q '^\[skip\]' "$out/logs/${j}_1.log" || fail "a finished link ran again (job $j)"; done
for j in $k3 $k4; do grep -q '^\[done\]' "$out/logs/${j}_1.log" || fail "job $j did not run its link"; done
for c in $fixed $f1 $f2 $f3; do [ -e $d/$c/run.h5 ] || fail "no $d/$c/run.h5"; done
/usr/bin/python3 - $d/$fixed $d/$f1 $d/$f2 $d/$f3 <<'PY' || fail "a link did not start from its predecessor's final state"
import sys, h5py
for pred, link in zip(sys.argv[1:], sys.argv[2:]):
    p, l = h5py.File(pred + "/run.h5"), h5py.File(link + "/run.h5")
    assert l.attrs["from"] == pred + "/run.h5" and l.attrs["from_digest"] == p["/final"].attrs["digest"], link
PY
submit "$manifest" >/dev/null 2>"$work/submit3.log" || fail "third submission"
grep -q 'nothing to run' "$work/submit3.log" || fail "a finished chain was submitted again"
for c in $fixed $f1 $f2 $f3; do
  /usr/bin/python3 "$src/tests/slurm/compare_runs.py" $d/$c/run.h5 "$work/local/$d/$c/run.h5" || fail "$c differs"
done
say "PASSED: a chain of four on Slurm, a failed link stopping only what follows it, equals the local make's bit for bit"
