#!/usr/bin/env bash
# compare --slurm against a real Slurm: a one-node cluster on this machine (Debian's slurm-wlm
# and munge, set up here: no systemd, proctrack/linuxproc, task/none, no accounting, the short
# host name as the node, non-default ports, key, sockets and spool in a temporary folder,
# daemons stopped by a trap). A compare submitted with --slurm --shards 4: the array completes
# and the merge job writes the runs.csv and summary.csv an unsharded compare of the plan writes.
# Exit 77 (ctest SKIP) with the reason where Slurm cannot start here.
# usage: slurm_cluster.sh GNCLAB OUT   (as root, from the source tree)
set -uo pipefail
gnclab=$1 out=$2
skip() { echo "SKIP: $*"; exit 77; }
for tool in slurmctld slurmd sbatch squeue munged; do
  command -v "$tool" >/dev/null || skip "$tool not found (third_party/setup.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" = 0 ] || skip "the test cluster's daemons run as root"
rm -rf "$out"; mkdir -p "$out"
work=$(mktemp -d /tmp/gnclab-slurm.XXXXXX)  # short: socket paths have a length limit
cleanup() {
  [ -f "$work/slurmd.pid" ] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [ -f "$work/slurmctld.pid" ] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
  [ -f "$work/munged.pid" ] && kill "$(cat "$work/munged.pid")" 2>/dev/null
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
head -c 1024 /dev/urandom >"$work/munge.key" && chmod 400 "$work/munge.key"
munged --force --key-file="$work/munge.key" --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munged.seed" || skip "munged did not start: $(tail -2 "$work/munged.log" 2>/dev/null)"
cat >"$work/slurm.conf" <<CONF
ClusterName=gnclabtest
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -3 "$work/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -3 "$work/slurmd.log" 2>/dev/null)"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.5
done
sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' ||
  skip "the node did not come up: $(sinfo 2>&1 | tail -2); $(tail -3 "$work/slurmd.log")"

scenario=tests/compare/scenarios/identical.toml
"$gnclab" compare "$scenario" --seeds 4 -o "$out/full" >/dev/null 2>&1
"$gnclab" compare "$scenario" --seeds 4 --jobs 1 --slurm --shards 4 -o "$out/cluster" || { echo "FAIL: --slurm failed"; exit 1; }
for _ in $(seq 240); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h 2>/dev/null)" ] || { echo "FAIL: jobs still queued after 2 minutes:"; squeue; tail -5 "$work/slurmctld.log"; exit 1; }
for f in runs.csv summary.csv; do
  cmp "$out/full/$f" "$out/cluster/$f" || { echo "FAIL: the merge job's $f differs from the unsharded compare's"; ls -R "$out/cluster" | head -30; cat "$out"/cluster/slurm/*.log 2>/dev/null | tail -20; exit 1; }
done
"$gnclab" compare status "$out/cluster"
echo "ok: 4 shards as a Slurm job array and the merge job after it: runs.csv and summary.csv equal the unsharded compare's"
