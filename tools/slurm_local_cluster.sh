#!/bin/bash
# A single-node Slurm cluster on this machine, for trying `spherebench study --slurm` and for the
# test that runs a study through Slurm: munged (if not running already), slurmctld and slurmd
# with a generated slurm.conf whose state, spool, pid and log files all live in DIR.
#   tools/slurm_local_cluster.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#   tools/slurm_local_cluster.sh stop DIR
# Needs root and Debian's slurm-wlm and munge packages. No cgroup plugins (containers usually
# lack the mounts): proctrack/linuxproc, task/none. Exits non-zero, saying why, when a daemon
# cannot start.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
action=$1
dir=$(realpath -m "$2")

die() { echo "slurm_local_cluster: $*" >&2; exit 1; }

start() {
  [[ $(id -u) -eq 0 ]] || die "needs root (slurmd runs jobs as their users; munged needs its folders)"
  for tool in munged munge unmunge slurmctld slurmd sinfo sbatch; do
    command -v "$tool" > /dev/null || die "$tool not found (apt-get install slurm-wlm munge)"
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  if ! munge -n 2> /dev/null | unmunge > /dev/null 2>&1; then
    [[ -f /etc/munge/munge.key ]] || die "no /etc/munge/munge.key (reinstall munge)"
    mkdir -p /var/log/munge /var/lib/munge /run/munge
    chown munge:munge /var/log/munge /var/lib/munge /run/munge
    chmod 700 /var/log/munge /var/lib/munge
    su -s /bin/sh munge -c munged || die "munged did not start (see /var/log/munge/munged.log)"
    touch "$dir/munged.started"
    for _ in $(seq 1 50); do
      munge -n 2> /dev/null | unmunge > /dev/null 2>&1 && break
      sleep 0.1
    done
    munge -n | unmunge > /dev/null 2>&1 || die "munged runs but credentials do not verify"
  fi
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  cat > "$dir/slurm.conf" << CONF
ClusterName=spherebench
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF" || die "slurmctld did not start (see $dir/log/slurmctld.log)"
  slurmd -f "$SLURM_CONF" || die "slurmd did not start (see $dir/log/slurmd.log)"
  for _ in $(seq 1 100); do
    if sinfo -h -o %T 2> /dev/null | grep -q idle; then
      echo "slurm_local_cluster: node $host idle ($cpus CPUs); export SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  die "the node did not become idle in 20 s: $(sinfo -h -o '%T %E' 2>&1 | head -1); see $dir/log/"
}

stop_pid_file() {
  local file=$1
  [[ -f $file ]] || return 0
  local pid
  pid=$(cat "$file")
  kill "$pid" 2> /dev/null || true
  for _ in $(seq 1 50); do
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  rm -f "$file"
}

stop() {
  stop_pid_file "$dir/slurmd.pid"
  stop_pid_file "$dir/slurmctld.pid"
  if [[ -f $dir/munged.started ]]; then
    stop_pid_file /run/munge/munged.pid
    rm -f "$dir/munged.started"
  fi
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
