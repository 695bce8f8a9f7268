#!/usr/bin/env bash
# DDS batches without start-up (issue 18, docs/performance.md "experiment_runner: episodes and
# batches"): the paper's 2/2 scenario, SEEDS immune episodes with --jobs 2 and start jitter,
# in one invocation: in process (ODE); over DDS on reused processes (the default), secured
# (the default bus) and --insecure; and over DDS on fresh processes per episode, secured
# (FRESH_SEEDS of them, default SEEDS / 5: they are slow). Prints each batch's wall time, per
# episode, and each against the in-process one. Every episode must end with a result.
# Usage: tools/bench/batch_reuse.sh [SEEDS] [FRESH_SEEDS]  (after colcon build; inside your
# network namespace). Env: ROS_DOMAIN_ID (default 184; the batches use it and the next one).
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
seeds=${1:-1000}
fresh_seeds=${2:-$((seeds / 5))}
source "$top/tools/bench/lib.sh"
runner_setup 184
scenario=$top/scenarios/paper_2dogs_2sheep.yaml
common=(--strategies immune --jobs 2 --start-jitter-m 0.1 --no-figures)
# The credentials are made once, before timing.
"$runner" run "$scenario" --seed 1 --out "$work/warmup" --quiet --no-figures >/dev/null
# batch NAME N ARGS...: runs it, prints "NAME N WALL_MS".
batch() {
  local name=$1 n=$2
  shift 2
  local t0
  t0=$(date +%s%N)
  "$runner" batch "$scenario" --seeds "$n" "${common[@]}" --out "$work/$name" "$@" \
    >"$work/$name.log" 2>&1 || { echo "batch $name failed:" >&2; tail -5 "$work/$name.log" >&2; exit 1; }
  echo "$name $n $((($(date +%s%N) - t0) / 1000000))"
}
{
  batch inproc "$seeds" --engine ode
  batch dds_reused "$seeds" --dds
  batch dds_insecure "$seeds" --dds --insecure
  batch dds_fresh "$fresh_seeds" --dds --fresh-processes
} | awk '{name[NR]=$1; n[NR]=$2; wall[NR]=$3/1000; per[NR]=wall[NR]/$2}
  END{printf "%-12s %8s %9s %13s %16s\n", "batch", "episodes", "wall [s]", "per episode", "vs in process";
      for (i = 1; i <= NR; i++)
        printf "%-12s %8d %9.1f %10.1f ms %15.2fx\n", name[i], n[i], wall[i], 1000*per[i], per[i]/per[1]}'
