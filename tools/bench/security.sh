#!/usr/bin/env bash
# What the secured bus costs (issue 17, docs/performance.md "DDS Security"): the paper's 2/2
# scenario over DDS lockstep, SEEDS episodes each way, interleaved in one invocation (insecure,
# secure, insecure, ...) so a change of machine load hits both alike. Per episode: start-up
# (processes, discovery and, secured, the handshakes and key exchange), the lockstep episode
# per control tick (the round: WorldState out, every command back), and CPU of all processes.
# Prints medians and the secured/unsecured ratio of each.
# Usage: tools/bench/security.sh [SEEDS]   (after colcon build; inside your network namespace)
# Env: ROS_DOMAIN_ID (default 183).
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
seeds=${1:-10}
source "$top/tools/bench/lib.sh"
runner_setup 183
scenario=$top/scenarios/paper_2dogs_2sheep.yaml
# The credentials are made once, before timing (the first secured run would pay for openssl).
"$runner" run "$scenario" --seed 1 --out "$work/warmup" --quiet --no-figures >/dev/null
for seed in $(seq 1 "$seeds"); do
  for mode in insecure secure; do
    flag=--insecure
    [ "$mode" = secure ] && flag=
    "$runner" run "$scenario" --seed "$seed" $flag --out "$work/$mode/$seed" --quiet \
      --no-figures >/dev/null || { echo "episode $mode seed $seed failed" >&2; exit 1; }
  done
done
/usr/bin/python3 - "$work" <<'PY'
import json, os, statistics, sys
work = sys.argv[1]
def stats(mode):
    rows = []
    for seed in sorted(os.listdir(os.path.join(work, mode)), key=int):
        j = json.load(open(os.path.join(work, mode, seed, "summary.json")))
        ph = j["wall_phases_s"]
        cpu = sum(v["user"] + v["system"] for v in j["cpu_s"].values())
        rows.append((ph["startup"], 1e3 * ph["run"] / max(j["ticks"], 1), cpu, j["outcome"]))
    return rows
rows = {m: stats(m) for m in ("insecure", "secure")}
med = {m: [statistics.median(r[i] for r in rows[m]) for i in range(3)] for m in rows}
print(f"paper_2dogs_2sheep over DDS lockstep, {len(rows['secure'])} episodes each, medians")
print(f"{'':22}{'unsecured':>12}{'secured':>12}{'ratio':>8}")
for i, (name, unit) in enumerate([("start-up", "s"), ("lockstep round", "ms"),
                                   ("CPU, all processes", "s")]):
    a, b = med["insecure"][i], med["secure"][i]
    print(f"{name + ' (' + unit + ')':22}{a:12.3f}{b:12.3f}{b / a:8.2f}")
outcomes = {m: sorted({r[3] for r in rows[m]}) for m in rows}
print("outcomes:", outcomes)
PY
uptime
