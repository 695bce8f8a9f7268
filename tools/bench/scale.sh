#!/usr/bin/env bash
# Dense flocks over DDS against a kinematic Python + numpy step of the same flock, in one
# invocation (issue 18's targets, docs/performance.md "Dense flocks"):
#   1. tools/bench/kinematic_flock.py, 5 dogs + 100 sheep (shepherd_gym's form: a Python loop
#      over the sheep), before and after the DDS runs (the mean is the reference);
#   2. experiment_runner run scenarios/flock_5dogs_100sheep.yaml over DDS lockstep: wall per
#      control tick of the episode phase (start-up and teardown excluded), target <= 1/5 of (1);
#   3. experiment_runner run scenarios/flock_10dogs_500sheep.yaml over DDS lockstep: real-time
#      factor of the episode phase, target >= 1.
#   4. the same two flocks with planar robots (robot_model.dynamics: planar, one body per robot
#      on the floor plane; docs/ode_world.md "Planar robots"), same seed.
#   5. issue 32's targets beside them: 10 + 500 planar over DDS at >= 2x real time with at most
#      a quarter of 53.7 ms of CPU per tick over all processes; scenarios/flock_10dogs_1000sheep
#      in process with immune_plus dogs at >= 3,000 robot x real time per core of CPU; and a
#      batch of the paper's 2/2 (BATCH episodes, default 200; the target says 1000) over DDS,
#      secured, on reused processes in <= 2x the wall of the same batch in process.
# Each run is 20 s of sim time (1001 ticks) with random placement (seed SEED), paper sheep.
# Prints the load average before and after: the 2 cores are shared, only the ratios travel.
# Usage: tools/bench/scale.sh [SEED]   (after colcon build; run inside your network namespace)
# Env: ROS_DOMAIN_ID (default 181; the DDS batch uses it and the next one), BATCH, KEEP=1
# keeps the episode folders (printed).
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
seed=${1:-1}
batch_episodes=${BATCH:-200}
source "$top/tools/bench/lib.sh"
runner_setup 181

py() { /usr/bin/python3 "$top/tools/bench/kinematic_flock.py" --sheep 100 --dogs 5 --steps 100 --json; }
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }
# run NAME: one DDS lockstep episode; prints "ms_per_tick realtime_factor ticks
# cpu_ms_per_tick_all_processes per-process-cpu"
run() {
  local out=$work/$1 scenario=$top/scenarios/$1.yaml
  [ -f "$scenario" ] || scenario=$work/$1.yaml
  "$runner" run "$scenario" --seed "$seed" --out "$out" --quiet --no-figures \
    >"$work/$1.log" 2>&1 || { echo "$1 failed:" >&2; tail -20 "$work/$1.log" >&2; exit 1; }
  /usr/bin/python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
run_s, sim_s = s["wall_phases_s"]["run"], s["sim_time_s"]
ticks = round(sim_s * 50) + 1
cpu = " ".join(f"{k}={v['user'] + v['system']:.2f}s" for k, v in s["cpu_s"].items())
total_ms = sum(v["user"] + v["system"] for v in s["cpu_s"].values()) / ticks * 1e3
print(f"{run_s / ticks * 1e3:.3f} {sim_s / run_s:.3f} {ticks} {total_ms:.2f} {cpu}")
PY
}

# The planar variants: the shipped scenario with one more key, written beside the episodes.
for flock in flock_5dogs_100sheep flock_10dogs_500sheep; do
  sed 's/^robots:$/robot_model: {dynamics: planar}\nrobots:/' "$top/scenarios/$flock.yaml" \
    >"$work/${flock}_planar.yaml"
  grep -q '^robot_model: {dynamics: planar}$' "$work/${flock}_planar.yaml" ||
    { echo "could not make the planar variant of $flock" >&2; exit 1; }
done

load0=$(cut -d' ' -f1-3 /proc/loadavg)
ref0=$(py)
read -r tick100 rtf100 ticks100 _ cpu100 < <(run flock_5dogs_100sheep)
read -r tick500 rtf500 ticks500 _ cpu500 < <(run flock_10dogs_500sheep)
read -r ptick100 prtf100 pticks100 _ pcpu100 < <(run flock_5dogs_100sheep_planar)
read -r ptick500 prtf500 pticks500 pcpu_ms500 pcpu500 < <(run flock_10dogs_500sheep_planar)
# In process, one core: robots x simulated seconds per CPU second.
/usr/bin/time -f '%U %S' -o "$work/inproc1000.time" "$runner" run \
  "$top/scenarios/flock_10dogs_1000sheep.yaml" --inproc --strategy immune_plus --seed "$seed" \
  --no-figures --no-trajectories --quiet --out "$work/inproc1000" >"$work/inproc1000.log" 2>&1 ||
  { echo "flock_10dogs_1000sheep in process failed:" >&2; tail -20 "$work/inproc1000.log" >&2; exit 1; }
inproc1000=$(/usr/bin/python3 - "$work/inproc1000/summary.json" "$work/inproc1000.time" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
user, system = map(float, open(sys.argv[2]).read().split()[-2:])
robots = len(s["dogs"]) + len(s["sheep"])
print(f"{robots} {s['sim_time_s']:.3f} {user + system:.3f}")
PY
)
# batch NAME ARGS...: the paper's 2/2, $batch_episodes episodes; prints its wall in ms.
batch() {
  local name=$1 t0
  shift
  t0=$(date +%s%N)
  "$runner" batch "$top/scenarios/paper_2dogs_2sheep.yaml" --seeds "$batch_episodes" \
    --strategies immune --jobs 2 --start-jitter-m 0.1 --no-figures --out "$work/$name" "$@" \
    >"$work/$name.log" 2>&1 || { echo "batch $name failed:" >&2; tail -5 "$work/$name.log" >&2; exit 1; }
  echo $((($(date +%s%N) - t0) / 1000000))
}
# The credentials are made once, before timing.
"$runner" run "$top/scenarios/paper_2dogs_2sheep.yaml" --seed 1 --out "$work/warmup" --quiet \
  --no-figures >/dev/null 2>&1
batch_inproc_ms=$(batch batch_inproc --engine ode)
batch_dds_ms=$(batch batch_dds --dds)
ref1=$(py)
load1=$(cut -d' ' -f1-3 /proc/loadavg)

/usr/bin/python3 - "$ref0" "$ref1" "$tick100" "$rtf100" "$ticks100" "$tick500" "$rtf500" \
  "$ticks500" "$load0" "$load1" "$cpu100" "$cpu500" \
  "$ptick100" "$prtf100" "$pticks100" "$ptick500" "$prtf500" "$pticks500" "$pcpu100" "$pcpu500" \
  "$pcpu_ms500" "$inproc1000" "$batch_episodes" "$batch_inproc_ms" "$batch_dds_ms" \
  <<'PY'
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
tick100, rtf100, n100, tick500, rtf500, n500 = map(float, sys.argv[3:9])
load0, load1, cpu100, cpu500 = sys.argv[9:13]
ptick100, prtf100, pn100, ptick500, prtf500, pn500 = map(float, sys.argv[13:19])
pcpu100, pcpu500 = sys.argv[19:21]
loop = (a["loop_ms"] + b["loop_ms"]) / 2
vec = (a["vectorized_ms"] + b["vectorized_ms"]) / 2
drift = max(a["loop_ms"], b["loop_ms"]) / min(a["loop_ms"], b["loop_ms"])
print(f"load average before {load0}, after {load1} (2 cores shared: compare ratios only)")
print(f"python+numpy kinematic step, 5 dogs + 100 sheep: {loop:.2f} ms (loop over sheep, "
      f"shepherd_gym's form; {a['loop_ms']:.2f} before, {b['loop_ms']:.2f} after), "
      f"{vec:.2f} ms vectorized")
if drift > 1.2:
    print(f"  the reference drifted {drift:.2f}x during the run: rerun on a quieter machine")
print(f"DDS lockstep 5 + 100: {tick100:.3f} ms per tick over {n100:.0f} ticks "
      f"({rtf100:.2f}x real time); cpu {cpu100}")
r = loop / tick100
print(f"  ratio python step / DDS tick: {r:.2f}x (target >= 5: "
      f"{'met' if r >= 5 else 'NOT met'}); against the vectorized step {vec / tick100:.2f}x")
print(f"DDS lockstep 10 + 500: {tick500:.3f} ms per tick over {n500:.0f} ticks, "
      f"{rtf500:.2f}x real time (target >= 1: {'met' if rtf500 >= 1 else 'NOT met'}); "
      f"cpu {cpu500}")
for label, t100, r100, c100, t500, r500, c500 in (
        ("wheeled", tick100, rtf100, cpu100, tick500, rtf500, cpu500),
        ("planar", ptick100, prtf100, pcpu100, ptick500, prtf500, pcpu500)):
    print(f"{label:8s} 5 + 100: {t100:.3f} ms per tick ({loop / t100:.2f}x the python step); "
          f"10 + 500: {t500:.3f} ms per tick, {r500:.2f}x real time")
    print(f"         cpu 5 + 100: {c100}")
    print(f"         cpu 10 + 500: {c500}")
print(f"planar against wheeled, same run: 5 + 100 tick {tick100 / ptick100:.2f}x faster, "
      f"10 + 500 {tick500 / ptick500:.2f}x faster")
pcpu_ms500 = float(sys.argv[21])
robots, sim_s, cpu_s = map(float, sys.argv[22].split())
episodes, inproc_ms, dds_ms = int(sys.argv[23]), float(sys.argv[24]), float(sys.argv[25])
met = lambda ok: "met" if ok else "NOT met"
print("issue 32's targets, this run:")
print(f"  5 + 100 over DDS, planar: {loop / ptick100:.2f}x faster per tick than the python step "
      f"(target >= 5: {met(loop / ptick100 >= 5)}); wheeled {loop / tick100:.2f}x")
print(f"  10 + 500 over DDS, planar: {prtf500:.2f}x real time (target >= 2: {met(prtf500 >= 2)}); "
      f"CPU per tick over all processes {pcpu_ms500:.1f} ms (target <= 13.4 ms, a quarter of "
      f"53.7: {met(pcpu_ms500 <= 13.4)})")
per_core = robots * sim_s / cpu_s
print(f"  10 + {robots - 10:.0f} in process, immune_plus, one core: {sim_s / cpu_s:.2f}x real time "
      f"per CPU second, {per_core:,.0f} robot x real time per core (target >= 3,000: "
      f"{met(per_core >= 3000)})")
ratio = dds_ms / inproc_ms
print(f"  paper 2/2 batch of {episodes} episodes, 2 jobs: in process {inproc_ms / 1000:.1f} s, "
      f"over DDS (secured, reused processes) {dds_ms / 1000:.1f} s: {ratio:.2f}x (target <= 2: "
      f"{met(ratio <= 2)}; the target counts 1000 episodes: BATCH=1000)")
PY
