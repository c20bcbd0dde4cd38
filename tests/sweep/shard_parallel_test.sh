#!/bin/sh
# Sharding across processes with GNU parallel, as on many machines: `--shard K/3` for K = 1..3
# run by parallel, their results.jsonl concatenated, must hold the same runs (the same lines,
# wall time aside) as the unsharded sweep. Exit 77 (CTest: skipped) without GNU parallel.
# usage: shard_parallel_test.sh DMIASIM SCENARIO WORKDIR
set -eu
dmiasim=$1 scenario=$2 work=$3
parallel=${DMIASIM_TEST_PARALLEL:-/usr/bin/parallel}  # override to test the skip
if [ ! -x "$parallel" ] || ! "$parallel" --version 2>/dev/null | grep -q 'GNU parallel'; then
  echo "GNU parallel not found at $parallel; skipped"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
sweep() { "$dmiasim" sweep "$scenario" --set planner.algorithm=astar,dmia --seeds 1-5 --quiet "$@"; }

sweep --jobs 2 --out "$work/whole"
# What each shard would do on its own machine (there: --out on local disk, then copied back).
"$parallel" --will-cite --halt now,fail=1 -j 3 \
  "$dmiasim" sweep "$scenario" --set planner.algorithm=astar,dmia --seeds 1-5 --quiet --jobs 1 \
  --shard {}/3 --out "$work/shard{}" ::: 1 2 3

# Wall time is the only field allowed to differ; lines sorted because the order is per shard.
canon() { sed 's/"planner_wall_ms":{[^}]*},\{0,1\}//' "$@" | sort; }
canon "$work/whole/results.jsonl" > "$work/whole.txt"
canon "$work"/shard1/results.jsonl "$work"/shard2/results.jsonl "$work"/shard3/results.jsonl > "$work/shards.txt"
whole=$(wc -l < "$work/whole.txt")
if [ "$whole" -ne 10 ]; then echo "unsharded sweep wrote $whole lines, expected 10"; exit 1; fi
for k in 1 2 3; do
  n=$(wc -l < "$work/shard$k/results.jsonl")
  if [ "$n" -lt 3 ] || [ "$n" -gt 4 ]; then echo "shard $k/3 wrote $n lines, expected 3 or 4"; exit 1; fi
done
if ! diff "$work/whole.txt" "$work/shards.txt"; then echo "the shards' union differs from the unsharded sweep"; exit 1; fi
# The report merges the shard folders into the same table as the unsharded folder's.
"$dmiasim" report "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged" > /dev/null
"$dmiasim" report "$work/whole" --out "$work/single" > /dev/null
# The CSV columns before median_plan_ms (the wall-time columns are last).
keep=$(head -1 "$work/single.csv" | tr , '\n' | grep -n '^median_plan_ms$' | cut -d: -f1)
keep=$((keep - 1))
cut -d, -f1-$keep "$work/merged.csv" > "$work/merged.cut"
cut -d, -f1-$keep "$work/single.csv" > "$work/single.cut"
diff "$work/merged.cut" "$work/single.cut"
echo "ok: 3 shards with GNU parallel = the unsharded sweep ($whole runs)"
rm -rf "$work"
