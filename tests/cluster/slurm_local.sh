#!/usr/bin/env bash
# A one-machine Slurm cluster for the cluster tier (tests/cluster/test_cluster.sh): munged,
# slurmctld and slurmd on localhost with their own ports, keys, state and logs under $1.
#   slurm_local.sh start DIR      (prints "export SLURM_CONF=DIR/slurm.conf")
#   slurm_local.sh stop DIR
# Exit 77 (skip) where the daemons are not installed or cannot start here.
set -euo pipefail
cmd=${1:?start|stop} dir=${2:?state folder}
if [ "$cmd" = stop ]; then
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill "$(cat "$dir/$p.pid")" 2>/dev/null || true
  done
  sleep 1
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill -9 "$(cat "$dir/$p.pid")" 2>/dev/null || true
  done
  exit 0
fi
for exe in munged mungekey slurmctld slurmd sbatch srun; do
  command -v "$exe" >/dev/null || { echo "skip: $exe not installed (scripts/setup --slurm)"; exit 77; }
done
mkdir -p "$dir"/{state,spool,log}
chmod 700 "$dir"
mungekey --create --keyfile="$dir/munge.key" --force >/dev/null 2>&1 || { echo "skip: mungekey failed"; exit 77; }
chmod 600 "$dir/munge.key"
munged --socket="$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" --force >/dev/null 2>&1 \
  || { echo "skip: munged cannot start here (see $dir/log/munged.log)"; exit 77; }
# Ports from the folder's name: two tiers on one machine do not meet.
base=$(( 20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000 ))
node=$(slurmd -C | head -1)
host=$(hostname -s)
cat >"$dir/slurm.conf" <<CONF
ClusterName=dicamptest
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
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
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
$node State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
sed -i "s/^NodeName=[^ ]*/NodeName=$host/" "$dir/slurm.conf"
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF" -c -i >/dev/null 2>&1 || { echo "skip: slurmctld cannot start (see $dir/log/slurmctld.log)"; exit 77; }
slurmd -f "$SLURM_CONF" >/dev/null 2>&1 || { echo "skip: slurmd cannot start (see $dir/log/slurmd.log)"; exit 77; }
for _ in $(seq 1 60); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 1
done
echo "skip: the node did not come up (sinfo: $(sinfo -h 2>&1 | head -1); see $dir/log/)"
exit 77
