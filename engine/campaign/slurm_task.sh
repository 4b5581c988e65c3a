# The task body of a `vibrochute campaign slurm` job array (engine/campaign/slurm.cpp writes the
# Slurm header and these variables above it, then this file, which the build embeds verbatim).
# shellcheck shell=bash
# shellcheck disable=SC2154  # vibrochute, requeue_max, resubmit, tasks, wait_for_lock, task, dir, base: set above
echo "[slurm] task $task of ${#tasks[@]}: $dir on $(hostname), job ${SLURM_JOB_ID:-?} (restart ${SLURM_RESTART_COUNT:-0}), $(date -u +%FT%TZ)"
# (A chain's link is left to run-case, which also reruns it if its predecessor changed.)
if [ "$wait_for_lock" = 0 ] && [ -e "$dir/run.h5" ]; then
  echo "[skip] $dir/run.h5 already done"
  exit 0
fi

# One task at a time runs a case, whichever submission started it: a case locked by another task
# is left to it (flock(1); where the filesystem has no locks the task says so and runs unlocked).
exec 8>>"$dir/run.lock"
if [ "$wait_for_lock" = 1 ]; then
  flock -E 200 8
else
  flock -n -E 200 8
fi
lock=$?
if [ "$lock" -eq 200 ]; then
  echo "[slurm] $dir is being run by another task: left to it"
  exit 0
fi

[ "$lock" -eq 0 ] || echo "[slurm] warning: no lock on $dir/run.lock (flock exit $lock): running unlocked"

# The bumpy base: the first task that needs it pours it, the others wait on the lock. It is written
# to a file of this job and renamed when complete, so a killed pour never leaves a base behind.
if [ ! -e "$base" ]; then
  exec 9>>"$base.lock"
  flock 9 || echo "[slurm] warning: no lock on $base.lock: pouring unlocked"
  if [ ! -e "$base" ]; then
    echo "[base] pouring $base"
    tmp="${base%.h5}.job${SLURM_JOB_ID:-$$}.h5"
    if ! "$vibrochute" base "${base%.h5}.toml" --set run.progress=off --out "$tmp"; then
      echo "[slurm] $dir: its base $base could not be poured"
      exit 1
    fi
    mv -f "$tmp" "$base"
  fi
  exec 9>&-
fi

# The run, in the background so that the shell can pass it the stop signals: USR1 from Slurm before
# the time limit, TERM from scancel (which also reaches the run itself). Either way the run writes
# its checkpoint and exits 75; the same command resumes it bit for bit.
stop=
child=
# shellcheck disable=SC2317  # invoked by the traps below
on_signal() {
  stop=$1
  if [ -n "$child" ]; then kill -TERM "$child" 2>/dev/null; fi
}
trap 'on_signal limit' USR1
trap 'on_signal cancel' TERM INT
"$vibrochute" campaign run-case "$dir" &
child=$!
if [ -n "$stop" ]; then kill -TERM "$child" 2>/dev/null; fi
while kill -0 "$child" 2>/dev/null; do wait "$child"; done
wait "$child"
rc=$?

case $rc in
  0) exit 0 ;;
  75)
    restarts=${SLURM_RESTART_COUNT:-0}
    if [ "$stop" = limit ] && [ "$restarts" -lt "$requeue_max" ]; then
      echo "[slurm] $dir: stopped before the time limit, checkpoint written: requeued ($((restarts + 1)) of at most $requeue_max), it resumes from the checkpoint"
      exec 8>&-
      # This task alone: the array's last task has the array's own job id, which names all of it.
      me=${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}
      scontrol requeue "$me" && exit 0
      echo "[slurm] scontrol requeue $me failed"
    fi
    echo "[slurm] $dir: interrupted (${stop:-signal}), checkpoint written; it resumes when resubmitted: $resubmit"
    exit 75
    ;;
  *)
    echo "[slurm] $dir: failed (exit $rc), see $dir/failed.log"
    exit "$rc"
    ;;
esac
