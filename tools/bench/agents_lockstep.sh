#!/usr/bin/env bash
# Lockstep control-loop overhead of the bus for 4 agent processes (by default 3 dog_agent +
# 1 sheep_agent running 2 sheep) against the test world, next to ddsperf's ping/pong round
# trip measured in the same invocation with the same loopback-only configuration
# (tools/ddsperf-local). One lockstep round = world publishes WorldState k -> every agent
# takes it, decides, publishes its ImmuneSignals and VelocityCommands of k -> the world holds
# every command of k (stamped on its receive thread, before its own thread is woken).
# Usage: tools/bench/agents_lockstep.sh [TICKS] [STRATEGY]
# Env: AGENTS_BIN (dir of dog_agent/sheep_agent), TEST_WORLD (lockstep_test_world path),
#      LAYOUT: 3+1 (default: 3 dogs, 1 sheep process with 2 sheep) or 2+2 (the paper's 2 dogs
#      and 2 sheep, one process each: 2 instead of 6 dog-to-dog signal deliveries per tick),
#      SCHED: batch (default, as experiment_runner runs lockstep episodes) or default.
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
ticks=${1:-3000}
strategy=${2:-immune}
bin=${AGENTS_BIN:-$top/install/herding_agents/lib/herding_agents}
test_world=${TEST_WORLD:-$top/build/herding_agents/lockstep_test_world}
[ -x "$bin/dog_agent" ] && [ -x "$test_world" ] || { echo "build herding_agents (with tests) first" >&2; exit 1; }
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-69}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

sched=${SCHED:-batch}
layout=${LAYOUT:-3+1}
case "$layout" in
  3+1) dogs=(1 2 3); sheep_procs=(10,11); world_dogs=(--dog 1,-0.9,-0.4,0 --dog 2,-0.9,0.0,0 --dog 3,-0.9,0.4,0) ;;
  2+2) dogs=(1 2); sheep_procs=(10 11); world_dogs=(--dog 1,-0.9,-0.4,0 --dog 2,-0.9,0.0,0) ;;
  *) echo "LAYOUT must be 3+1 or 2+2" >&2; exit 2 ;;
esac
source "$top/tools/bench/lib.sh"
read -r dl50 dl99 < <(ddsperf_rtt listener)
read -r dw50 dw99 < <(ddsperf_rtt waitset)

cat > "$work/agent.yaml" <<YAML
seed: 1
strategy: {name: $strategy}
perception: {detection_range_m: 3.0}
comm: {peer_wait_timeout_s: 0.2, start_with_dogs: [$(IFS=,; echo "${dogs[*]}")]}
YAML
pids=()
for id in "${dogs[@]}"; do
  "$bin/dog_agent" --config "$work/agent.yaml" --robot-id $id --sched "$sched" --insecure 2>"$work/dog$id.err" & pids+=($!)
done
for ids in "${sheep_procs[@]}"; do
  "$bin/sheep_agent" --config "$work/agent.yaml" --robot-ids "$ids" --sched "$sched" --insecure 2>"$work/sheep$ids.err" & pids+=($!)
done
cpu0=$(busy_cpu_us)
"$test_world" "${world_dogs[@]}" --sched "$sched" \
        --sheep 10,-0.3,-0.5,0 --sheep 11,-0.3,0.3,0 --wait-for $(( ${#dogs[@]} + 2 )) --run-on \
        --max-ticks "$ticks" --stats > "$work/world.out" || true
cpu1=$(busy_cpu_us)
for p in "${pids[@]}"; do kill -TERM "$p"; done
wait "${pids[@]}" 2>/dev/null || true
# The reference again after the run, averaged with the first (see ddsperf_after).
read -r dl50 dl99 < <(ddsperf_after listener "$dl50" "$dl99")
read -r dw50 dw99 < <(ddsperf_after waitset "$dw50" "$dw99")
dlcpu=$(ddsperf_cpu_per_rtt listener)
round=$(grep '^ROUND' "$work/world.out")
p50=$(echo "$round" | sed 's/.*p50_us=\([0-9.]*\).*/\1/')
p90=$(echo "$round" | sed 's/.*p90_us=\([0-9.]*\).*/\1/')
p99=$(echo "$round" | sed 's/.*p99_us=\([0-9.]*\).*/\1/')
mean=$(echo "$round" | sed 's/.*mean_us=\([0-9.]*\).*/\1/')
timeouts=$(grep -ho 'peer_wait_timeouts=[0-9]*' "$work"/dog*.err | tr '\n' ' ')
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
echo "$(grep '^RESULT' "$work/world.out")"
echo "agents: $timeouts"
printf '%-44s %9s %9s %9s %14s %14s\n' "measurement" "p50 [us]" "p99 [us]" "mean" "p50/ddsperf-ws" "p50/ddsperf-li"
printf '%-44s %9s %9s %9s %14s %14s\n' "ddsperf round trip, listener (12 B)" "$dl50" "$dl99" "-" "$(ratio "$dl50" "$dw50")" "1.00"
printf '%-44s %9s %9s %9s %14s %14s\n' "ddsperf round trip, waitset (12 B)" "$dw50" "$dw99" "-" "1.00" "$(ratio "$dw50" "$dl50")"
printf '%-44s %9s %9s %9s %14s %14s\n' "lockstep round, $layout procs ($strategy, $sched, p90 $p90)" "$p50" "$p99" "$mean" "$(ratio "$p50" "$dw50")" "$(ratio "$p50" "$dl50")"
# What the round costs in CPU, every process and the kernel included (the whole run of the
# world, its start barrier too, over its ticks), against what one ddsperf round trip costs.
# With every core busy a round cannot be shorter than its CPU divided by the cores: that floor
# over ddsperf's round trip is the best ratio this message pattern can reach on this machine.
cores=$(nproc)
cpu_round=$(awk -v c=$((cpu1 - cpu0)) -v n="$ticks" 'BEGIN{printf "%.1f", c / n}')
echo "cpu: lockstep round ${cpu_round} us of CPU over $cores cores ($(ratio "$cpu_round" "$dlcpu") x ddsperf's listener round trip, ${dlcpu} us);" \
  "floor at full load $(awk -v c="$cpu_round" -v k="$cores" 'BEGIN{printf "%.1f", c / k}') us =" \
  "$(awk -v c="$cpu_round" -v k="$cores" -v d="$dl50" 'BEGIN{printf "%.2f", c / k / d}') x ddsperf's listener round trip"
