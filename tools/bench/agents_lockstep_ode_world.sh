#!/usr/bin/env bash
# Lockstep control-loop cost with the REAL ode_world executable (ODE physics) and the same
# 4 agent processes as tools/bench/agents_lockstep.sh (3 dog_agent + 1 sheep_agent running
# 2 sheep), next to ddsperf's round trip, all in one invocation with the loopback-only
# configuration (tools/ddsperf-local).
# ode_world prints no per-round latency, so the per-tick cost is measured from the outside:
# wall time of a run of SHORT+TICKS ticks minus a run of SHORT ticks, divided by TICKS
# (start-up, discovery and the start barrier cancel out). Mean only, no percentiles.
# The physics is not the bus: ode_world reports the time it spent stepping (the robots drive,
# so an idle world with its robots at rest would not do), and the agents the time spent in
# their strategies; both are subtracted the same way to give the bus's part of a tick.
# Usage: tools/bench/agents_lockstep_ode_world.sh [TICKS] [STRATEGY]
# Env: AGENTS_BIN (dir of dog_agent/sheep_agent), ODE_WORLD (ode_world path),
#      PHYSICS_HZ (physics.rate_hz, default 1000 as in the default world; control is 50 Hz),
#      SCHED: batch (default, as experiment_runner runs lockstep episodes) or default,
#      LAYOUT: 3+1 (default: 3 dogs, 1 sheep process with 2 sheep) or 2+2 (the paper's 2 dogs
#      and 2 sheep, one process each), as in tools/bench/agents_lockstep.sh.
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
ticks=${1:-3000}
strategy=${2:-immune}
short=200
physics_hz=${PHYSICS_HZ:-1000}
sched=${SCHED:-batch}
layout=${LAYOUT:-3+1}
case "$layout" in
  3+1) dogs=(1 2 3); sheep_procs=(10,11) ;;
  2+2) dogs=(1 2); sheep_procs=(10 11) ;;
  *) echo "LAYOUT must be 3+1 or 2+2" >&2; exit 2 ;;
esac
bin=${AGENTS_BIN:-$top/install/herding_agents/lib/herding_agents}
world_exe=${ODE_WORLD:-$top/install/ode_world/bin/ode_world}
[ -x "$bin/dog_agent" ] && [ -x "$world_exe" ] || { echo "build herding_agents and ode_world first" >&2; exit 1; }
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-68}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source "$top/tools/bench/lib.sh"
read -r dl50 dl99 < <(ddsperf_rtt listener)
read -r dw50 dw99 < <(ddsperf_rtt waitset)

cat > "$work/world_model.yaml" <<YAML
physics: {rate_hz: $physics_hz, control_rate_hz: 50, seed: 1}
arena: {safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}}
YAML
server() {  # $1: expected controllers (flow list), $2: start-up timeout [s]
  cat <<YAML
world: world_model.yaml
clock: {mode: lockstep, command_deadline_s: 1.0, startup_timeout_s: $2}
expected_controllers: $1
robots:
  - {id: 1, role: dog, x_m: -0.9, y_m: -0.4, yaw_rad: 0.0}
  - {id: 2, role: dog, x_m: -0.9, y_m: 0.0, yaw_rad: 0.0}
$([ "${#dogs[@]}" -eq 3 ] && echo "  - {id: 3, role: dog, x_m: -0.9, y_m: 0.4, yaw_rad: 0.0}")
  - {id: 10, role: sheep, x_m: -0.3, y_m: -0.5}
  - {id: 11, role: sheep, x_m: -0.3, y_m: 0.3}
YAML
}
server "[$(IFS=,; echo "${dogs[*]}"), 10, 11]" 30.0 > "$work/lockstep.yaml"
cat > "$work/agent.yaml" <<YAML
seed: 1
strategy: {name: $strategy}
perception: {detection_range_m: 3.0}
comm: {peer_wait_timeout_s: 0.2, start_with_dogs: [$(IFS=,; echo "${dogs[*]}")]}
YAML

now() { date +%s.%N; }
# Wall seconds of one ode_world run of $2 ticks with server file $1 (agents running or not).
world_run() {
  local t0 t1
  t0=$(now)
  "$world_exe" --config "$1" --max-ticks "$2" --sched "$sched" 2>"$work/world_$2.err"
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.6f", b-a}'
}
per_tick_us() { awk -v l="$1" -v s="$2" -v n="$ticks" 'BEGIN{printf "%.1f", (l-s)/n*1e6}'; }
# Physics [us] per tick of the TICKS ticks between the two runs, from ode_world's summary lines.
physics_of() { sed -n 's/.*physics \([0-9.]*\) us per tick.*/\1/p' "$work/world_$1.err"; }

pids=()
for id in "${dogs[@]}"; do
  "$bin/dog_agent" --config "$work/agent.yaml" --robot-id $id --sched "$sched" --insecure 2>"$work/dog$id.err" & pids+=($!)
done
for ids in "${sheep_procs[@]}"; do
  "$bin/sheep_agent" --config "$work/agent.yaml" --robot-ids "$ids" --sched "$sched" --insecure 2>"$work/sheep$ids.err" & pids+=($!)
done
cpu0=$(busy_cpu_us)
lock_short=$(world_run "$work/lockstep.yaml" $short)
cpu1=$(busy_cpu_us)
lock_long=$(world_run "$work/lockstep.yaml" $((short + ticks)))
cpu2=$(busy_cpu_us)
lock=$(per_tick_us "$lock_long" "$lock_short")
physics=$(awk -v a="$(physics_of $short)" -v b="$(physics_of $((short + ticks)))" -v s="$short" \
  -v n="$ticks" 'BEGIN{printf "%.1f", (b*(s+n)-a*s)/n}')
for p in "${pids[@]}"; do kill -TERM "$p"; done
wait "${pids[@]}" 2>/dev/null || true
# The slowest agent's mean decision (the agents decide in parallel, up to 2 at a time here).
decide=$(grep -ho 'decide_us=[0-9.]*' "$work"/dog*.err "$work"/sheep*.err | cut -d= -f2 | sort -g | tail -n1)

echo "physics per tick: short run $(physics_of $short) us, long run $(physics_of $((short + ticks))) us" >&2
# The reference again after the run, averaged with the first (see ddsperf_after).
read -r dl50 dl99 < <(ddsperf_after listener "$dl50" "$dl99")
read -r dw50 dw99 < <(ddsperf_after waitset "$dw50" "$dw99")
dlcpu=$(ddsperf_cpu_per_rtt listener)
timeouts=$(grep -ho 'peer_wait_timeouts=[0-9]*' "$work"/dog*.err | tr '\n' ' ')
sessions=$(grep -ho 'sessions=[0-9]*' "$work"/dog1.err)
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
bus=$(awk -v a="$lock" -v p="$physics" -v d="$decide" 'BEGIN{printf "%.1f", a-p-d}')
echo "physics ${physics_hz} Hz; world (lockstep, $((short + ticks)) ticks): $(tail -n1 "$work/world_$((short + ticks)).err")"
echo "agents: $timeouts $sessions"
printf '%-52s %10s %10s %14s %14s\n' "measurement" "p50 [us]" "mean [us]" "/ddsperf-ws" "/ddsperf-li"
printf '%-52s %10s %10s %14s %14s\n' "ddsperf round trip, listener (12 B)" "$dl50" "-" "$(ratio "$dl50" "$dw50")" "1.00"
printf '%-52s %10s %10s %14s %14s\n' "ddsperf round trip, waitset (12 B)" "$dw50" "-" "1.00" "$(ratio "$dw50" "$dl50")"
printf '%-52s %10s %10s %14s %14s\n' "ode_world lockstep, $layout procs ($strategy, $sched)" "-" "$lock" "$(ratio "$lock" "$dw50")" "$(ratio "$lock" "$dl50")"
printf '%-52s %10s %10s %14s %14s\n' "  of which physics (ode_world's own timing)" "-" "$physics" "-" "-"
printf '%-52s %10s %10s %14s %14s\n' "  of which decisions (slowest agent's mean)" "-" "$decide" "-" "-"
printf '%-52s %10s %10s %14s %14s\n' "  of which the bus (the rest)" "-" "$bus" "$(ratio "$bus" "$dw50")" "$(ratio "$bus" "$dl50")"
# CPU per tick, every process and the kernel, by the same difference of a long and a short run
# (tools/bench/lib.sh busy_cpu_us). Physics runs alone while every agent waits; the rest is
# spread over the cores at best, so physics + the rest / cores is the shortest tick possible.
cores=$(nproc)
cpu_tick=$(awk -v a=$((cpu1 - cpu0)) -v b=$((cpu2 - cpu1)) -v n="$ticks" 'BEGIN{printf "%.1f", (b - a) / n}')
floor=$(awk -v c="$cpu_tick" -v p="$physics" -v k="$cores" 'BEGIN{printf "%.1f", p + (c - p) / k}')
echo "cpu: ${cpu_tick} us per tick over $cores cores ($(ratio "$cpu_tick" "$dlcpu") x ddsperf's listener round trip, ${dlcpu} us);" \
  "floor (physics + rest / cores) ${floor} us = $(ratio "$floor" "$dl50") x ddsperf's listener round trip"
