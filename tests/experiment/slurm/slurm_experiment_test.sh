#!/usr/bin/env bash
# `huddle experiment --slurm` on a real one-node Slurm cluster (scripts/slurm-cluster.sh):
# 1. a plain 4-task array, which proves the cluster schedules and runs jobs;
# 2. the small experiment (tests/experiment/testdata/slurm_small.toml) played once on this
#    machine (-j 2) and once as a 4-task array submitted by `--slurm --shards 4 --submit` with
#    its dependent merge; the merged results must equal the single run's, byte for byte.
# Every step that waits on Slurm runs under `timeout`: sbatch --wait retries for ever when
# slurmctld is gone. Prints how long each part took.
# Usage: slurm_experiment_test.sh HUDDLE_BINARY [CLUSTER_RECORD]
#   CLUSTER_RECORD: the file scripts/slurm-cluster.sh start --record wrote (CTest's fixture);
#   without it the test starts a cluster of its own and stops it at the end.
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: slurm_experiment_test.sh HUDDLE_BINARY [CLUSTER_RECORD]" >&2
  exit 2
fi
huddle=$(realpath "$1")
record=${2:-}
source_dir=$(cd "$(dirname "$0")/../../.." && pwd)
cluster="$source_dir/scripts/slurm-cluster.sh"
experiment="$source_dir/tests/experiment/testdata/slurm_small.toml"

work=$(mktemp -d "${TMPDIR:-/tmp}/huddle-slurm-test.XXXXXX")
own_cluster=0
cleanup() {
  [ "$own_cluster" = 0 ] || "$cluster" stop || true
  rm -rf "$work"
}
trap cleanup EXIT

# Assigned first: a failing command substitution inside eval's argument would go unnoticed.
if [ -n "$record" ]; then
  cluster_env=$("$cluster" env --record "$record")
else
  cluster_env=$("$cluster" start)
  own_cluster=1
fi
eval "$cluster_env"

now() { date +%s.%N; }
seconds_since() { awk -v start="$1" -v end="$(now)" 'BEGIN { printf "%.1f s", end - start }'; }

# What went wrong, from the jobs' side, before the test fails.
show_logs() {
  local log
  for log in "$@"; do
    [ -s "$log" ] && { echo "--- $log:"; tail -n 20 "$log"; }
  done
  return 0
}
fail() {
  echo "FAIL: $*"
  show_logs "$work"/array/*.out "$work"/slurm/slurm/logs/*.out "$HUDDLE_SLURM_CLUSTER"/log/*.log
  exit 1
}

# Waits until the cluster has no job left (it is this test's alone), at most $1 seconds.
wait_for_empty_queue() {
  local deadline=$(($(date +%s) + $1))
  while [ -n "$(timeout 10 squeue -h -o %A)" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "jobs still queued after $1 s: $(squeue 2>&1)"
    sleep 0.5
  done
}

# --- 1. A plain array: every task runs, with its own index.
mkdir "$work/array"
cat >"$work/array/task.sh" <<'EOF'
#!/bin/sh
echo "task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID"
EOF
started=$(now)
timeout 120 sbatch --wait --array=0-3 --output="$work/array/task-%a.out" "$work/array/task.sh" \
  >/dev/null || fail "the plain array failed (sbatch --wait: $?)"
for task in 0 1 2 3; do
  grep -q "^task $task of job " "$work/array/task-$task.out" 2>/dev/null ||
    fail "array task $task did not run"
done
echo "a 4-task array: $(seconds_since "$started")"

# --- 2. The experiment, on this machine and as an array; the same results.
[ -f "$experiment" ] || fail "no $experiment: the experiment this test plays is missing"
started=$(now)
timeout 300 "$huddle" experiment "$experiment" -j 2 --out "$work/local" >"$work/local.log" 2>&1 ||
  { cat "$work/local.log"; fail "the experiment on this machine failed"; }
echo "the experiment on this machine (-j 2): $(seconds_since "$started")"

started=$(now)
timeout 60 "$huddle" experiment "$experiment" --slurm --shards 4 --submit --out "$work/slurm" \
  >"$work/submit.log" 2>&1 || { cat "$work/submit.log"; fail "--slurm --submit failed"; }
[ -f "$work/slurm/slurm/run.sbatch" ] && [ -f "$work/slurm/slurm/merge.sbatch" ] ||
  fail "--slurm wrote no run.sbatch and merge.sbatch into $work/slurm/slurm"
wait_for_empty_queue 300
echo "the experiment as a 4-task array and its merge: $(seconds_since "$started")"
for shard in 0 1 2 3; do
  [ -d "$work/slurm/shards/$shard" ] || fail "shard $shard wrote nothing"
done
[ -f "$work/slurm/results.json" ] || fail "the merge wrote no results.json"

# The results are the contract, byte for byte: a complete run rewrites trials.jsonl in trial
# order, so it too is the same whatever -j or the shards.
for file in trials.jsonl results.json results.csv results.txt report.html; do
  [ -f "$work/local/$file" ] || fail "the single run wrote no $file"
  cmp "$work/local/$file" "$work/slurm/$file" || fail "$file differs from the single run's"
done
echo "the merged results equal the single run's"
