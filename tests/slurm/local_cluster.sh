#!/usr/bin/env bash
# A one-node Slurm cluster on localhost from Debian's packages (slurm-wlm, munge), every file in one
# folder: munged with its own key and socket, slurmctld and slurmd as root on free ports, 2 CPUs,
# partition `vibrotest`, no cgroups (proctrack/linuxproc, task/none), no accounting. For
# tests/slurm/run_slurm_test.sh, and to try `vibrochute campaign slurm` by hand:
#
#   tests/slurm/local_cluster.sh start /tmp/vc-cluster   # prints the SLURM_CONF to export
#   export SLURM_CONF=/tmp/vc-cluster/slurm.conf         # then sbatch, squeue, scancel reach it
#   tests/slurm/local_cluster.sh stop /tmp/vc-cluster    # cancels its jobs, stops the daemons
#
# Sourced, it defines cluster_start DIR and cluster_stop DIR (the test's trap calls the latter).
# Needs root (slurmd starts the jobs as their user; CI runs as root).

# The folder must be searchable by all (munged checks every folder above its socket), and short
# (a socket path holds at most 107 bytes).
cluster_start() {
  local dir=$1
  mkdir -p "$dir/ctld" "$dir/spool" "$dir/log"
  chmod 755 "$dir"
  local host ctld_port slurmd_port
  host=$(hostname -s)
  read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
  dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge.key"
  # --origin: no look-up of this machine's name, which a container may not resolve.
  munged --socket="$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
    --seed-file="$dir/munge.seed" --log-file="$dir/log/munged.log" --origin=127.0.0.1 >"$dir/log/munged.out" 2>&1 ||
    { echo "munged did not start: $(cat "$dir/log/munged.out")"; return 1; }
  cat >"$dir/slurm.conf" <<EOF
# One node on localhost (tests/slurm/local_cluster.sh; slurm.conf(5)); no cgroups, no accounting.
ClusterName=vibrochute-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again (120 s by default).
AuthInfo=socket=$dir/munge.socket,cred_expire=10
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
SlurmdParameters=config_overrides
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
KillWait=15
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=vibrotest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -i >"$dir/log/slurmctld.out" 2>&1 || { echo "slurmctld did not start: $(tail -n 5 "$dir/log/slurmctld.log")"; return 1; }
  slurmd -N "$host" >"$dir/log/slurmd.out" 2>&1 || { echo "slurmd did not start: $(tail -n 5 "$dir/log/slurmd.log")"; return 1; }
  local k
  for k in $(seq 120); do
    [ "$(sinfo -h -N -o %t 2>/dev/null)" = idle ] && return 0
    sleep 0.5
  done
  echo "the node did not come up idle in 60 s: $(sinfo -N 2>&1)"
  return 1
}

# Cancels every job of the cluster and waits (at most a minute) for them to end, so that no task
# outlives its slurmd; then stops slurmd, slurmctld and munged by the ids in their pid files.
cluster_stop() {
  local dir=$1 k f pid
  [ -f "$dir/slurm.conf" ] || return 0
  export SLURM_CONF=$dir/slurm.conf
  if [ -f "$dir/slurmctld.pid" ] && [ -n "$(squeue -h -o %A 2>/dev/null)" ]; then
    scancel --full $(squeue -h -o %A | sort -u) 2>/dev/null
    for k in $(seq 60); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 1
    done
  fi
  for f in slurmd slurmctld munged; do
    [ -f "$dir/$f.pid" ] || continue
    pid=$(cat "$dir/$f.pid")
    kill "$pid" 2>/dev/null || continue
    for k in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
  done
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  export PATH="$PATH:/usr/sbin:/sbin"
  case ${1:-} in
    start)
      [ $# -eq 2 ] || { echo "usage: $0 start|stop DIR"; exit 2; }
      dir=$(readlink -f "$2")
      cluster_start "$dir"
      echo "cluster up: export SLURM_CONF=$dir/slurm.conf"
      ;;
    stop)
      [ $# -eq 2 ] || { echo "usage: $0 start|stop DIR"; exit 2; }
      cluster_stop "$(readlink -f "$2")"
      echo "cluster stopped"
      ;;
    *)
      echo "usage: $0 start|stop DIR"
      exit 2
      ;;
  esac
fi
