#!/usr/bin/python3
"""Learning curve of the immune memory: batches of K-episode sequences, carried against fresh.

    /usr/bin/python3 learning_curve.py K OUT_PREFIX LABEL=BATCH_DIR [LABEL=BATCH_DIR ...]

Each BATCH_DIR is an `experiment_runner batch` folder (one strategy) of seeds first..first+N-1;
episode i of a sequence is seed first + s*K + i - 1 (what `batch --carry-memory K` runs in
order; a fresh batch of the same seeds is the paired control). Writes OUT_PREFIX.md (per
episode index 1..K and label: sequences, success with its 95% Wilson interval, mean time to
herd of the successes with its 95% interval, mean share of the flock in at the end, memory
hit rate and size) and OUT_PREFIX.{png,svg}. Where the memory reports decisions_changed
(immune_plus's response memory) the table also gives the time to herd with each failure counted
at its time limit (so both arms average the same episodes), the decisions the memory changed
and the responses it judged per episode, and a paired line per episode index: sequences whose
outcome differs between the first two labels.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def wilson(k, n, z=1.959964):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def mean_ci(v):
    if not v:
        return float("nan"), float("nan"), float("nan")
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, m, m
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    h = 1.959964 * s / math.sqrt(len(v))
    return m, m - h, m + h


def episodes(folder):
    """seed -> summary of every episode with a herding result."""
    out = {}
    root = os.path.join(folder, "episodes")
    for strategy in os.listdir(root):
        for ep in os.listdir(os.path.join(root, strategy)):
            path = os.path.join(root, strategy, ep, "summary.json")
            if not os.path.exists(path):
                continue
            with open(path) as f:
                j = json.load(f)
            if j.get("outcome") in ("success", "time_limit"):
                out[j["seed"]] = j
    return out


def curve(eps, k):
    first = min(eps) if eps else 1
    rows = []
    for i in range(1, k + 1):
        at = [j for s, j in eps.items() if (s - first) % k == i - 1]
        ok = [j for j in at if j["outcome"] == "success"]
        lo, hi = wilson(len(ok), len(at))
        herd = mean_ci([j["time_to_herd_s"] for j in ok])
        frac = mean_ci([j.get("fraction_in_zone_at_end", 0.0) for j in at])
        mem = [j["memory"] for j in at if "memory" in j]
        hit = mean_ci([m["hit_rate"] for m in mem])
        size = mean_ci([m["size_total"] for m in mem])
        # A failure counts at its time limit, so both arms average over the same episodes.
        capped = mean_ci([j["time_to_herd_s"] if j["outcome"] == "success" else j["sim_time_s"]
                          for j in at])
        changed = mean_ci([m.get("decisions_changed_total", 0) for m in mem])
        judged = mean_ci([m.get("responses_worked_total", 0) + m.get("responses_failed_total", 0)
                          for m in mem])
        rows.append({"i": i, "n": len(at), "success": len(ok) / len(at) if at else float("nan"),
                     "lo": lo, "hi": hi, "herd": herd, "frac": frac, "hit": hit, "size": size,
                     "capped": capped, "changed": changed, "judged": judged,
                     "outcomes": {(s - first) // k: j["outcome"] for s, j in eps.items()
                                  if (s - first) % k == i - 1},
                     "responses": any("decisions_changed_total" in m for m in mem)})
    return rows


def main():
    if len(sys.argv) < 4 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    k, prefix = int(sys.argv[1]), sys.argv[2]
    curves = []
    for arg in sys.argv[3:]:
        label, folder = arg.split("=", 1)
        curves.append((label, curve(episodes(folder), k)))
    responses = any(r["responses"] for _, rows in curves for r in rows)
    lines = ["| memory | episode | sequences | success [95% Wilson] | time to herd, mean "
             "[95% CI] (s) | in zone at end, mean | memory hit rate, mean | memory size, mean |"
             + (" time to herd or limit, mean [95% CI] (s) | decisions changed, mean | responses "
                "judged, mean |" if responses else ""),
             "|---|---|---|---|---|---|---|---|" + ("---|---|---|" if responses else "")]
    for label, rows in curves:
        for r in rows:
            h, f, hit, size = r["herd"], r["frac"], r["hit"], r["size"]
            line = (f"| {label} | {r['i']} | {r['n']} | {100 * r['success']:.0f}% "
                    f"[{100 * r['lo']:.0f}-{100 * r['hi']:.0f}%] | {h[0]:.2f} [{h[1]:.2f}-"
                    f"{h[2]:.2f}] | {100 * f[0]:.0f}% | {100 * hit[0]:.1f}% | {size[0]:.0f} |")
            if responses:
                c = r["capped"]
                line += (f" {c[0]:.1f} [{c[1]:.1f}-{c[2]:.1f}] | {r['changed'][0]:.1f} | "
                         f"{r['judged'][0]:.1f} |")
            lines.append(line)
    if responses and len(curves) >= 2:
        (a, ra), (b, rb) = curves[0], curves[1]
        lines += ["", f"| episode | {a} success, {b} failure | {a} failure, {b} success |",
                  "|---|---|---|"]
        for x, y in zip(ra, rb):
            both = set(x["outcomes"]) & set(y["outcomes"])
            ok_a = {q for q in both if x["outcomes"][q] == "success"}
            ok_b = {q for q in both if y["outcomes"][q] == "success"}
            win, loss = len(ok_a - ok_b), len(ok_b - ok_a)
            lines.append(f"| {x['i']} | {win} | {loss} |")
    with open(prefix + ".md", "w") as out:
        out.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for n, (label, rows) in enumerate(curves):
        x = [r["i"] + 0.08 * (n - len(curves) / 2) for r in rows]
        ax1.errorbar(x, [100 * r["success"] for r in rows],
                     yerr=[[100 * (r["success"] - r["lo"]) for r in rows],
                           [100 * (r["hi"] - r["success"]) for r in rows]],
                     marker="o", capsize=3, label=label)
        ax2.errorbar(x, [r["herd"][0] for r in rows],
                     yerr=[[r["herd"][0] - r["herd"][1] for r in rows],
                           [r["herd"][2] - r["herd"][0] for r in rows]],
                     marker="o", capsize=3, label=label)
    ax1.set_xlabel("episode in the sequence")
    ax1.set_ylabel("success (%), 95% Wilson")
    ax2.set_xlabel("episode in the sequence")
    ax2.set_ylabel("time to herd (s), successes, mean, 95% CI")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    n_seq = max((r["n"] for _, rows in curves for r in rows), default=0)
    fig.suptitle(f"Immune memory learning curves: {n_seq} sequences of {k} episodes")
    for ext in ("png", "svg"):
        fig.savefig(f"{prefix}.{ext}", dpi=120, bbox_inches="tight")
    return 0


if __name__ == "__main__":
    sys.exit(main())
