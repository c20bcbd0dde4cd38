#!/bin/bash
# A dmiasim sweep spread over a Slurm job array: array task i runs shard i of N.
#
#   sbatch --array=1-8 tools/slurm-sweep.sbatch scenarios/paper/fig7-crawler.yaml \
#       --set planner.algorithm=dmia,ais --set planner.dmia.danger_radius=2,4,8,16 --seeds 1-20
#
# Task ids must be 1-based and contiguous: submit with --array=1-N (not 0-(N-1)). dmiasim's
# --shard K/N takes 1 <= K <= N, so the task id is passed as K unchanged and
# SLURM_ARRAY_TASK_COUNT (= N for --array=1-N) as N. An array submitted as --array=0-7 is
# refused below rather than silently skipping a slice; steps (1-8:2) or lists (1,3,5) are too.
#
# Each task writes $SWEEP_OUT/shard-K-of-N/ (default out/sweep-$SLURM_ARRAY_JOB_ID); a
# resubmission with the same SWEEP_OUT resumes every shard. Afterwards:
#   dmiasim report $SWEEP_OUT/shard-*
# Environment: DMIASIM (the binary; default: dmiasim on PATH), SWEEP_OUT, and the usual
# sbatch options (--cpus-per-task sets --jobs).
#SBATCH --job-name=dmiasim-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
#SBATCH --signal=B:TERM@60
set -euo pipefail

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "slurm-sweep.sbatch: submit as a job array: sbatch --array=1-N $0 SCENARIO.yaml [sweep options]" >&2
  exit 2
fi
k=$SLURM_ARRAY_TASK_ID
n=$SLURM_ARRAY_TASK_COUNT
min=${SLURM_ARRAY_TASK_MIN:-1}
max=${SLURM_ARRAY_TASK_MAX:-$n}
if [ "$min" -ne 1 ] || [ "$max" -ne "$n" ]; then
  echo "slurm-sweep.sbatch: the array must be --array=1-N (got ids $min..$max for $n tasks)" >&2
  exit 2
fi
if [ $# -lt 1 ]; then
  echo "slurm-sweep.sbatch: give the scenario file and the sweep options" >&2
  exit 2
fi

dmiasim=${DMIASIM:-dmiasim}
out=${SWEEP_OUT:-out/sweep-${SLURM_ARRAY_JOB_ID}}
jobs=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out"

# --signal=B:TERM@60 sends SIGTERM to this script 60 s before the time limit; pass it on, so the
# sweep stops starting runs, keeps results.jsonl complete and exits 143 (resubmit to resume).
"$dmiasim" sweep "$@" --shard "$k/$n" --jobs "$jobs" --out "$out/shard-$k-of-$n" &
pid=$!
trap 'kill -TERM "$pid" 2>/dev/null' TERM INT
set +e
wait "$pid"
rc=$?
if [ "$rc" -gt 128 ] && kill -0 "$pid" 2>/dev/null; then wait "$pid"; rc=$?; fi  # the trap ran: wait for the exit
exit "$rc"
