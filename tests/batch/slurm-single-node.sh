#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurm-wlm and munge) for the batch tests, started as root
# without systemd in a folder of its own and torn down afterwards:
#   tests/batch/slurm-single-node.sh start DIR   # prints the SLURM_CONF to export
#   tests/batch/slurm-single-node.sh stop DIR
# munged runs on a private socket (AuthInfo=socket=), slurmctld and slurmd on ports of their
# own, so a Slurm the machine may already run is not touched. Installs slurm-wlm and munge
# with apt-get when missing. Exit 77 when that is impossible: the daemons need root (and an
# apt-get to install them with); a failed install or start is exit 1.
set -uo pipefail
cmd=${1:-} dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
conf=$dir/slurm.conf

stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill "$(cat "$dir/$p.pid")" 2>/dev/null
  done
  sleep 1
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill -9 "$(cat "$dir/$p.pid")" 2>/dev/null
    rm -f "$dir/$p.pid"
  done
  return 0
}
[ "$cmd" = stop ] && { stop; exit 0; }
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null; then
    echo "slurm-single-node: slurm-wlm/munge missing and cannot be installed here" >&2; exit 77
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null ||
    { echo "slurm-single-node: apt-get install slurm-wlm munge failed" >&2; exit 1; }
fi
[ "$(id -u)" -eq 0 ] || { echo "slurm-single-node: the daemons need root" >&2; exit 77; }

mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 755 "$dir/munge"
[ -f "$dir/munge.key" ] || { dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 2>/dev/null; chmod 400 "$dir/munge.key"; }
munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge.key" \
  --log-file="$dir/munged.log" --pid-file="$dir/munged.pid" --seed-file="$dir/munge.seed" ||
  { echo "slurm-single-node: munged did not start (see $dir/munged.log)" >&2; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
cat >"$conf" <<EOF
ClusterName=rea-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=batch Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf
slurmctld -f "$conf" || { echo "slurm-single-node: slurmctld did not start (see $dir/slurmctld.log)" >&2; stop; exit 1; }
slurmd -f "$conf" || { echo "slurm-single-node: slurmd did not start (see $dir/slurmd.log)" >&2; stop; exit 1; }
for _ in $(seq 1 120); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && { echo "$conf"; exit 0; }
  sleep 0.5
done
echo "slurm-single-node: the node did not become idle in 60 s (see $dir/slurmctld.log, $dir/slurmd.log)" >&2
sinfo >&2
stop
exit 1
