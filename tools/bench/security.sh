#!/usr/bin/env bash
# What the secured bus costs (issues 17 and 29, docs/performance.md "DDS Security"): the
# paper's 2/2 scenario over DDS lockstep, SEEDS episodes per mode, interleaved in one
# invocation (insecure, encrypt, sign, insecure, ...) so a change of machine load hits all
# alike. encrypt is the default governance (AES-GCM data, discovery and liveliness); sign is
# `make-security --protection sign` (GMAC: integrity and authentication, no confidentiality).
# Per episode: start-up (processes, discovery and, secured, the handshakes and key exchange),
# the lockstep episode per control tick (the round: WorldState out, every command back), and
# CPU of all processes. Prints medians, each mode's ratio to insecure, and the round against
# ddsperf's listener round trip measured before and after in the same invocation (lib.sh).
# Usage: tools/bench/security.sh [SEEDS]   (after colcon build; inside your network namespace)
# Env: ROS_DOMAIN_ID (default 183), also ddsperf's domain.
set -euo pipefail
top="$(cd "$(dirname "$0")/../.." && pwd)"
seeds=${1:-10}
source "$top/tools/bench/lib.sh"
runner_setup 183
scenario=$top/scenarios/paper_2dogs_2sheep.yaml
read -r d50 d99 < <(ddsperf_rtt listener)
# The credentials are made before timing (the first secured run would pay for openssl).
"$top/tools/make-security" "$work/creds-encrypt" --dogs 1,2 --protection encrypt >/dev/null
"$top/tools/make-security" "$work/creds-sign" --dogs 1,2 --protection sign >/dev/null
for seed in $(seq 1 "$seeds"); do
  for mode in insecure encrypt sign; do
    flag=--insecure
    [ "$mode" != insecure ] && flag="--secure $work/creds-$mode"
    "$runner" run "$scenario" --seed "$seed" $flag --out "$work/$mode/$seed" --quiet \
      --no-figures >/dev/null || { echo "episode $mode seed $seed failed" >&2; exit 1; }
  done
done
read -r d50 d99 < <(ddsperf_after listener "$d50" "$d99")
echo "ddsperf listener round trip p50 $d50 us (mean of before and after)"
/usr/bin/python3 - "$work" "$d50" <<'PY'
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
modes = ("insecure", "encrypt", "sign")
rows = {m: stats(m) for m in modes}
med = {m: [statistics.median(r[i] for r in rows[m]) for i in range(3)] for m in rows}
ddsperf_us = float(sys.argv[2])
print(f"paper_2dogs_2sheep over DDS lockstep, {len(rows['sign'])} episodes each, medians")
print(f"{'':22}" + "".join(f"{m:>10}" for m in modes) +
      f"{'enc/ins':>9}{'sign/ins':>9}{'sign/enc':>9}")
for i, (name, unit) in enumerate([("start-up", "s"), ("lockstep round", "ms"),
                                   ("CPU, all processes", "s")]):
    a, e, g = (med[m][i] for m in modes)
    print(f"{name + ' (' + unit + ')':22}{a:10.3f}{e:10.3f}{g:10.3f}{e / a:9.2f}{g / a:9.2f}"
          f"{g / e:9.2f}")
print(f"{'round / ddsperf rtt':22}" +
      "".join(f"{1e3 * med[m][1] / ddsperf_us:10.1f}" for m in modes))
outcomes = {m: sorted({r[3] for r in rows[m]}) for m in rows}
print("outcomes:", outcomes)
PY
uptime
