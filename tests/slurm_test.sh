#!/bin/sh
# SPDX-License-Identifier: MIT
# A sweep as a Slurm job array on a single-node Slurm started here, merged,
# and compared byte for byte with the same sweep run in one process.
#
#   sh tests/slurm_test.sh AMPHIBOX SOURCE_DIR
#
# Starts munged (its own key and socket), slurmctld and slurmd as plain
# processes with a slurm.conf in a temporary folder (nothing in /etc or
# /run), submits assets/slurm/submit.sh, and stops exactly the daemons it
# started, by their PIDs. Where Slurm cannot start it says why and fails.
set -eu
AMPHIBOX=$1 SRC=$2
T=$(mktemp -d /tmp/amph_slurm_XXXXXX)
started=""
cleanup() {
  for f in $started; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 1
  for f in $started; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null || true
  done
  rm -rf "$T"
}
trap cleanup EXIT
fail() { echo "slurm_test: $*" >&2; for l in "$T"/log/*.log "$T"/munge/log; do [ -f "$l" ] && tail -5 "$l" >&2; done; exit 1; }
for p in munged slurmctld slurmd sbatch sinfo; do
  command -v $p >/dev/null 2>&1 || fail "$p is not installed (sh .ci/setup.sh installs slurmctld slurmd slurm-client munge)"
done
t0=$(date +%s)
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log" "$T/work"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/key" bs=1024 count=1 2>/dev/null
chmod 400 "$T/munge/key"
munged -f --key-file="$T/munge/key" --socket="$T/munge/sock" --pid-file="$T/munge/pid" \
  --log-file="$T/munge/log" --seed-file="$T/munge/seed" || fail "munged did not start"
started="$T/munge/pid"
munge -S "$T/munge/sock" -n | unmunge -S "$T/munge/sock" >/dev/null || fail "munge does not work"
cpus=$(nproc)
cat > "$T/slurm.conf" <<CONF
ClusterName=test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/sock
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldLogFile=$T/log/ctld.log
SlurmdLogFile=$T/log/d.log
SlurmctldPidFile=$T/ctld.pid
SlurmdPidFile=$T/d.pid
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -c || fail "slurmctld did not start"
started="$started $T/ctld.pid"
slurmd -c || fail "slurmd did not start"
started="$started $T/d.pid"
i=0
until sinfo -h -o %T 2>/dev/null | grep -q idle; do
  i=$((i + 1)); [ $i -lt 60 ] || fail "the node did not come up in 30 s"; sleep 0.5
done
t1=$(date +%s)
SWEEP="sweep motor.omega 20 40 1 foot.cx_back 1.65,2.15 settle 2 measure 2"
cd "$T/work"
"$AMPHIBOX" -c "$SWEEP out whole.csv" >/dev/null
AMPHIBOX="$AMPHIBOX" sh "$SRC/assets/slurm/submit.sh" 4 "$T/work/merged.csv" "$SWEEP" || fail "the job array or the merge failed"
[ -f merged.csv ] || fail "no merged.csv"
for k in 1 2 3 4; do [ -f "shard_$k.csv" ] || fail "no shard_$k.csv"; done
cmp -s whole.csv merged.csv || fail "the merged shards differ from the unsharded sweep"
t2=$(date +%s)
echo "slurm_test: 4 shards on Slurm merged to the unsharded sweep byte for byte ($(wc -l < merged.csv) lines); Slurm up in $((t1 - t0)) s, the job in $((t2 - t1)) s"
