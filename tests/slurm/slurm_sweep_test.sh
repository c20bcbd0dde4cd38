#!/bin/bash
# A one-node Slurm cluster on this machine, started and stopped here: munged, slurmctld and slurmd
# on localhost, every file (config, key copy, sockets, state, logs) in WORKDIR. Submits
# tools/slurm-sweep.sbatch as a 3-task array job, waits (bounded), and checks that the union of
# the shards' results.jsonl equals the unsharded sweep's (wall time aside), as
# tests/sweep/shard_parallel_test.sh does for GNU parallel, and that `dmiasim report` merges the
# shard folders into the same table.
# Exit 77 (CTest: skipped, with the reason) when it cannot start: not root, binaries or the munge
# key missing, or a daemon that does not come up (its log is printed).
# usage: slurm_sweep_test.sh DMIASIM SBATCH_SCRIPT SCENARIO WORKDIR
set -euo pipefail
dmiasim=$1 script=$2 scenario=$3 work=$4
skip() { echo "slurm test skipped: $*"; exit 77; }

[ "$(id -u)" -eq 0 ] || skip "needs root to run munged, slurmctld and slurmd (here uid $(id -u))"
export PATH="$PATH:/usr/sbin:/sbin"
for b in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$b" >/dev/null 2>&1 || skip "$b not found (tools/setup --extras installs slurm-wlm and munge)"
done
key=${DMIASIM_MUNGE_KEY:-/etc/munge/munge.key}
[ -r "$key" ] || skip "no munge key at $key (mungekey --create makes one)"

rm -rf "$work"
mkdir -p "$work"/{munge,state,spool,out}
chmod 700 "$work/munge"
work=$(cd "$work" && pwd)
pids=()
cleanup() {
  # Stop only the daemons started here, by the PIDs they wrote.
  for f in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    if [ -s "$f" ]; then kill "$(cat "$f")" 2>/dev/null || true; fi
  done
  sleep 0.5
  for f in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    if [ -s "$f" ] && kill -0 "$(cat "$f")" 2>/dev/null; then kill -9 "$(cat "$f")" 2>/dev/null || true; fi
  done
}
trap cleanup EXIT
show_log() { echo "---- $1"; tail -n 30 "$1" 2>/dev/null || true; }

# munged with its own socket (a system munged, if any, is left alone).
install -m 0400 "$key" "$work/munge/munge.key"
sock="$work/munge/munge.socket"
munged --force --socket="$sock" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" 2>"$work/munge/start.err" ||
  { cat "$work/munge/start.err"; skip "munged did not start"; }
munge -n --socket="$sock" | unmunge --socket="$sock" >/dev/null || { show_log "$work/munge/munged.log"; skip "munge credentials do not round-trip"; }

host=$(hostname -s)
# Ports from the PID, so two runs on one machine do not meet.
cport=$((20000 + ($$ % 20000) * 2)) dport=$((cport + 1))
conf="$work/slurm.conf"
cat > "$conf" <<EOF
ClusterName=dmiasimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$cport
SlurmdPort=$dport
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=dmiasim Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$conf"
slurmctld -f "$conf" -i || { show_log "$work/slurmctld.log"; skip "slurmctld did not start"; }
slurmd -f "$conf" || { show_log "$work/slurmd.log"; skip "slurmd did not start"; }
up=0
for _ in $(seq 1 60); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qx 'idle'; then up=1; break; fi
  sleep 0.5
done
if [ "$up" -ne 1 ]; then
  sinfo 2>&1 || true
  show_log "$work/slurmctld.log"; show_log "$work/slurmd.log"
  skip "the node did not become idle within 30 s"
fi
echo "cluster up: $(sinfo -h -o '%P %D %T %C')"

sweep_args=(--set planner.algorithm=astar,dmia --seeds 1-5 --quiet)
"$dmiasim" sweep "$scenario" "${sweep_args[@]}" --jobs 2 --out "$work/whole"

# What a user types (README, "Sweeps on a real cluster"), with one CPU per task on this node.
job=$(cd "$work" && DMIASIM="$dmiasim" SWEEP_OUT="$work/out" \
  sbatch --parsable --array=1-3 --cpus-per-task=1 --time=00:05:00 "$script" "$scenario" "${sweep_args[@]}")
job=${job%%;*}
echo "submitted array job $job"
deadline=$((SECONDS + 45))
while squeue -h -j "$job" 2>/dev/null | grep -q .; do
  if [ "$SECONDS" -gt "$deadline" ]; then
    squeue -j "$job" || true
    scancel "$job" || true
    show_log "$work/slurmctld.log"; show_log "$work/slurmd.log"
    echo "FAIL: the array job did not finish within 45 s"
    exit 1
  fi
  sleep 0.5
done
for k in 1 2 3; do
  state=$(scontrol show job "${job}_$k" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 || true)
  if [ "$state" != "JobState=COMPLETED" ]; then
    echo "FAIL: task $k: ${state:-no state}"
    cat "$work"/slurm-"${job}"_"$k".out 2>/dev/null || true
    exit 1
  fi
done

canon() { sed 's/"planner_wall_ms":{[^}]*},\{0,1\}//' "$@" | sort; }
canon "$work/whole/results.jsonl" > "$work/whole.txt"
shards=("$work"/out/shard-*-of-3)
if [ "${#shards[@]}" -ne 3 ]; then echo "FAIL: expected 3 shard folders, got: ${shards[*]}"; exit 1; fi
canon "${shards[@]/%//results.jsonl}" > "$work/shards.txt"
whole=$(wc -l < "$work/whole.txt")
if [ "$whole" -ne 10 ]; then echo "FAIL: the unsharded sweep wrote $whole lines, expected 10"; exit 1; fi
for s in "${shards[@]}"; do
  n=$(wc -l < "$s/results.jsonl")
  if [ "$n" -lt 3 ] || [ "$n" -gt 4 ]; then echo "FAIL: $s wrote $n lines, expected 3 or 4"; exit 1; fi
done
if ! diff "$work/whole.txt" "$work/shards.txt"; then echo "FAIL: the shards' union differs from the unsharded sweep"; exit 1; fi
"$dmiasim" report "${shards[@]}" --out "$work/merged" > /dev/null
"$dmiasim" report "$work/whole" --out "$work/single" > /dev/null
keep=$(head -1 "$work/single.csv" | tr , '\n' | grep -n '^median_plan_ms$' | cut -d: -f1)
keep=$((keep - 1))
diff <(cut -d, -f1-$keep "$work/merged.csv") <(cut -d, -f1-$keep "$work/single.csv")
echo "ok: array job $job (3 tasks on a one-node Slurm cluster) = the unsharded sweep ($whole runs)"
cleanup
trap - EXIT
rm -rf "$work"
