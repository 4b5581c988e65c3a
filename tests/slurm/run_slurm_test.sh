#!/usr/bin/env bash
# A campaign on a real Slurm (issue 9): starts a one-node cluster on localhost from Debian's packages
# (tests/slurm/local_cluster.sh: munged, slurmctld, slurmd; 2 CPUs; every file in a temporary
# folder), submits the smoke tier of tests/slurm/campaign.toml as a job array with `vibrochute campaign slurm --submit`; stops the long
# task midway with the signal Slurm sends before a time limit (it checkpoints and requeues itself,
# and resumes), then cancels it midway (scancel), resubmits, and checks that
#   - the stopped task wrote its checkpoint and no product, each time; the resubmission ran only that
#     case and resumed it from the checkpoint; a third submission finds nothing to run;
#   - every product exists and equals, bit for bit, the product of the same case made locally by
#     `make -f campaigns/campaign.mk` (tests/slurm/compare_runs.py: every dataset and attribute but
#     the process's provenance), and so does the base the array poured;
#   - `make` finds the cluster's products up to date (it would only reduce and plot).
# The daemons are always stopped (trap), and their jobs cancelled first.
#
# Usage: tests/slurm/run_slurm_test.sh VIBROCHUTE SOURCE_DIR WORK_DIR
# Exit 0 passed, 1 failed, 77 skipped (CTest SKIP_RETURN_CODE): the packages are missing, or not root.
set -euo pipefail
readonly SKIP=77 BOUND=240  # seconds any one wait may take
[ $# -eq 3 ] || { echo "usage: $0 VIBROCHUTE SOURCE_DIR WORK_DIR"; exit 2; }
bin=$(readlink -f "$1")
src=$(readlink -f "$2")
work=$3
export PATH="$PATH:/usr/sbin:/sbin"
unset MAKEFLAGS MFLAGS MAKELEVEL  # this may run under `make test`: the local make here is its own

skip() { echo "SKIPPED: $*"; exit $SKIP; }
missing=
for p in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo flock; do
  command -v "$p" >/dev/null || missing="$missing $p"
done
[ -z "$missing" ] || skip "no$missing on PATH: install Debian's slurm-wlm and munge (make deps does) to run the Slurm test"
[ "$(id -u)" -eq 0 ] || skip "needs root: munged and slurmd run as root here and slurmd starts the jobs (CI runs as root)"
/usr/bin/python3 -c "import h5py, numpy" || { echo "FAIL: /usr/bin/python3 lacks h5py or numpy (make deps)"; exit 1; }

t0=$(date +%s)
say() { echo "[$(($(date +%s) - t0)) s] $*"; }
manifest=$src/tests/slurm/campaign.toml
tiers=$src/campaigns/tiers.toml
rm -rf "$work"
mkdir -p "$work/cluster" "$work/local"
source "$src/tests/slurm/local_cluster.sh"
state=$(mktemp -d /tmp/vibrochute-slurm.XXXXXX)  # short: it holds munged's socket
local_pid=

show_logs() {
  for f in "$state"/log/* "$work"/cluster/runs/slurm/*/logs/* "$work"/local.log "$work"/submit*.log; do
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
  if [ -n "$local_pid" ]; then kill -- -"$local_pid" 2>/dev/null; wait "$local_pid" 2>/dev/null; fi
  rm -rf "$state"
  say "cluster stopped"
  exit $rc
}
trap teardown EXIT
trap 'exit 1' INT TERM

# Until the command succeeds, at most BOUND seconds.
wait_for() {
  local what=$1
  shift
  local deadline=$(($(date +%s) + BOUND))
  until "$@"; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "waited ${BOUND} s for $what"
    sleep 0.5
  done
}

# ---- The reference: the same cases made locally, by the campaign makefile (in the background, in
# a process group of its own, so that the teardown stops all of it).
set -m
(
  cd "$work/local"
  mkdir -p build/plan
  "$bin" campaign plan "$manifest" --tier smoke --tiers "$tiers" --makefile build/plan/slurm-test.smoke.mk
  targets=$("$bin" campaign list "$manifest" --tier smoke --tiers "$tiers" | awk '{print $3 "/run.h5"}')
  make --no-print-directory -f "$src/campaigns/campaign.mk" FIGS=slurm-test FIDELITY=smoke VIBROCHUTE="$bin" $targets
) >"$work/local.log" 2>&1 &
local_pid=$!
set +m

# ---- The cluster (tests/slurm/local_cluster.sh).
cluster_start "$state" || fail "the cluster did not start"
say "cluster up: node $(sinfo -h -N -o %N), $(sinfo -h -o %c) CPUs, SLURM_CONF=$SLURM_CONF"

# ---- Submit the smoke tier as an array, at most 2 tasks at a time.
cd "$work/cluster"
submit() {
  "$bin" campaign slurm "$manifest" --tier smoke --tiers "$tiers" --max-running 2 --partition vibrotest --submit
}
job=$(submit 2>"$work/submit1.log") || fail "campaign slurm --submit: $(cat "$work/submit1.log")"
cat "$work/submit1.log"
out=runs/slurm/slurm-test.smoke
grep -q '^#SBATCH --array=1-3%2$' "$out/array.sbatch" || fail "no --array=1-3%2 in $out/array.sbatch"
[ "$(wc -l <"$out/cases.txt")" -eq 3 ] || fail "$out/cases.txt should list 3 cases"
grep -q "^$job " "$out/jobs.txt" || fail "job $job not recorded in $out/jobs.txt"
cases=$(cat "$out/cases.txt")  # a resubmission rewrites the list with what is left
long=$(sed -n 3p "$out/cases.txt")
grep -q long "$long/label.txt" || fail "the third case should be the long one"
say "submitted array $job: $(tr '\n' ' ' <"$out/cases.txt")"

# ---- The long task, stopped twice while it runs, each time a few seconds after its run started.
starts() { grep -c '^\[start\]' "$out/logs/${job}_3.log" 2>/dev/null || true; }
running_since() { [ -e "$long/running.pid" ] && [ "$(starts)" -ge "$1" ]; }
task_state() { squeue -h -j "${job}_3" -o %T 2>/dev/null; }
wait_for "the long task to start" running_since 1
sleep 3
[ ! -e "$long/run.h5" ] || fail "the long case finished before it could be stopped: make it longer"
# What Slurm sends to the batch shell --stop-before seconds before the time limit (--signal=B:USR1):
# the run checkpoints, and the task requeues itself. Slurm holds a requeued job back for the job
# credential's lifetime (slurm.conf AuthInfo cred_expire, 120 s by default, 10 s here).
say "USR1 to the batch shell of ${job}_3, as at its time limit"
scancel --batch --signal=USR1 "${job}_3"
requeued() { [ "$(task_state)" = PENDING ]; }
wait_for "task ${job}_3 to be requeued" requeued
grep -q 'stopped before the time limit, checkpoint written: requeued (1 of at most 3)' "$out/logs/${job}_3.log" ||
  fail "task 3 did not requeue itself"
[ -e "$long/run.h5.checkpoint" ] || fail "no checkpoint $long/run.h5.checkpoint after the time-limit signal"
wait_for "the requeued task to start again" running_since 2
grep -q "resuming $long/run.h5 from its checkpoint" "$out/logs/${job}_3.log" || fail "the requeued task did not resume"
grep -q 'restart 1)' "$out/logs/${job}_3.log" || fail "the requeued task does not know it restarted"
sleep 3
[ ! -e "$long/run.h5" ] || fail "the long case finished before it could be cancelled: make it longer"
say "scancel ${job}_3 while it runs"
scancel "${job}_3"
array_done() { [ -z "$(squeue -h -j "$1" 2>/dev/null)" ]; }
wait_for "array $job to end" array_done "$job"
say "array $job ended: $(scontrol show job "${job}_3" | grep -o 'JobState=[A-Z]*')"
scontrol show job "${job}_3" | grep -q 'JobState=CANCELLED' || fail "task ${job}_3 is not CANCELLED"
grep -q 'interrupted (cancel), checkpoint written' "$out/logs/${job}_3.log" || fail "task 3 did not report its checkpoint"
[ -e "$long/run.h5.checkpoint" ] || fail "no checkpoint $long/run.h5.checkpoint"
[ ! -e "$long/run.h5" ] && [ ! -e "$long/run.h5.partial" ] || fail "a cancelled case left a product"
for d in $(sed -n 1,2p <<<"$cases"); do [ -e "$d/run.h5" ] || fail "no $d/run.h5"; done

# ---- Resubmit: only the cancelled case is left, and it resumes from its checkpoint.
job2=$(submit 2>"$work/submit2.log") || fail "resubmission: $(cat "$work/submit2.log")"
cat "$work/submit2.log"
grep -q '3 cases, 2 finished, 1 to run' "$work/submit2.log" || fail "the resubmission should run 1 case"
wait_for "array $job2 to end" array_done "$job2"
say "array $job2 ended: $(scontrol show job "$job2" | grep -o 'JobState=[A-Z]*')"
grep -q "resuming $long/run.h5 from its checkpoint" "$out/logs/${job2}_1.log" || fail "the resubmitted case did not resume"
[ -e "$long/run.h5" ] || fail "no $long/run.h5 after the resubmission"
[ ! -e "$long/run.h5.checkpoint" ] || fail "the checkpoint outlived its finished run"
job3=$(submit 2>"$work/submit3.log") || fail "third submission: $(cat "$work/submit3.log")"
grep -q 'nothing to run' "$work/submit3.log" && [ -z "$job3" ] || fail "a finished campaign was submitted again"
leftovers=$(find runs -name '*.partial' -o -name failed.log -o -name '*.job*.h5')
[ -z "$leftovers" ] || fail "left behind: $leftovers"

# ---- Back on the workstation: make finds every product up to date.
mkdir -p build/plan
"$bin" campaign plan "$manifest" --tier smoke --tiers "$tiers" --makefile build/plan/slurm-test.smoke.mk
make -q -f "$src/campaigns/campaign.mk" FIGS=slurm-test FIDELITY=smoke VIBROCHUTE="$bin" \
  $(sed 's|$|/run.h5|' <<<"$cases") || fail "make would rerun cases the cluster finished"

# ---- Bit for bit against the local products.
wait "$local_pid" || { local_pid=; fail "the local make failed: $(tail -n 20 "$work/local.log")"; }
local_pid=
for d in $cases; do
  /usr/bin/python3 "$src/tests/slurm/compare_runs.py" "$d/run.h5" "$work/local/$d/run.h5" || fail "$d differs"
done
for b in runs/bases/*.h5; do
  /usr/bin/python3 "$src/tests/slurm/compare_runs.py" "$b" "$work/local/$b" || fail "$b differs"
done
say "PASSED: 3 cases on Slurm (one requeued and cancelled midway, resumed twice) equal the local make's bit for bit"
