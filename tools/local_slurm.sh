#!/bin/bash
# A one-node Slurm of this machine in a folder, for trying the Slurm executor (doc/cluster.md,
# "A lateral tuning study through Slurm"): the configuration of tests/exec/local_slurm.h (munge
# key, slurm.conf with this host as the only node, all CPUs, partition "test") written into DIR,
# and munged, slurmctld and slurmd started as root in the background, their process ids in
# DIR/*.pid. Nothing outside DIR is written or changed.
#
#   sudo tools/local_slurm.sh start DIR   # prints the `export SLURM_CONF=...` line to use
#   sudo tools/local_slurm.sh stop DIR    # stops the three daemons it started (by their pids)
#
# Needs root (slurmd starts the jobs as their users) and the Debian packages slurm-wlm and munge
# (scripts/install-deps). Exit status 0 when the node came up idle within 60 s.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
[[ $# -eq 2 ]] || usage
cmd=$1
dir=$(realpath -m "$2")

stop() {
  for d in slurmd slurmctld munged; do
    f="$dir/$d.daemon.pid"
    [[ -f $f ]] || continue
    pid=$(cat "$f")
    if kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$f"
  done
}

case $cmd in
  stop)
    stop
    exit 0
    ;;
  start) ;;
  *) usage ;;
esac

[[ $(id -u) -eq 0 ]] || { echo "$0: slurmd must run as root to start jobs" >&2; exit 1; }
for p in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$p" >/dev/null || [[ -x /usr/sbin/$p ]] ||
    { echo "$0: $p not found (Debian packages slurm-wlm and munge)" >&2; exit 1; }
done
PATH=$PATH:/usr/sbin
host=$(hostname)
mkdir -p "$dir"/state "$dir"/spool
chmod 755 "$dir"
key=$dir/munge.key
socket=$dir/munge.sock
[[ -f $key ]] || mungekey --create --keyfile="$key"
# ports from this shell's pid, as local_slurm.h: two of them on one machine do not collide
port=$((21000 + ($$ % 4000) * 2))
cpus=$(nproc)
cat >"$dir/slurm.conf" <<EOF
ClusterName=lipmwalklocal
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# a CPU a finished task frees is refilled at the next scheduling pass: by default up to 3 s later
# (batch_sched_delay=3; doc/cluster.md, "Throughput on this machine")
SchedulerParameters=batch_sched_delay=0
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
PlugStackConfig=$dir/plugstack.conf
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: >"$dir/plugstack.conf"
export SLURM_CONF=$dir/slurm.conf

# each daemon in the foreground, in the background of this script; its pid kept for `stop`
setsid munged --foreground --force --key-file="$key" --socket="$socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" \
  >>"$dir/munged.out" 2>&1 </dev/null &
echo $! >"$dir/munged.daemon.pid"
for _ in $(seq 100); do [[ -S $socket ]] && break; sleep 0.1; done
[[ -S $socket ]] || { echo "$0: munged did not start ($dir/munged.log)" >&2; stop; exit 1; }
setsid slurmctld -D -i -f "$SLURM_CONF" >>"$dir/slurmctld.out" 2>&1 </dev/null &
echo $! >"$dir/slurmctld.daemon.pid"
setsid slurmd -D -f "$SLURM_CONF" -N "$host" >>"$dir/slurmd.out" 2>&1 </dev/null &
echo $! >"$dir/slurmd.daemon.pid"
for _ in $(seq 200); do
  if [[ $(sinfo -h -N -o %T 2>/dev/null) == idle* ]]; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.3
done
echo "$0: the node did not come up idle within 60 s ($dir/slurmctld.log, $dir/slurmd.log)" >&2
stop
exit 1
