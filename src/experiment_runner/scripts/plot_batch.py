#!/usr/bin/python3
"""Comparison figure of a batch folder written by `experiment_runner batch` / `merge`.

    /usr/bin/python3 install/experiment_runner/lib/experiment_runner/plot_batch.py BATCH_DIR

Reads results.json, writes BATCH_DIR/comparison.{png,svg}: success rate with its 95% Wilson
interval per strategy (labelled on every bar, 0% included), the mean fraction of the flock in
the zone at the end with its 95% interval (partial success), and the distribution of time to
herd (successful episodes). The title states the engine, the start jitter and the seed count.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def setting(res, cells):
    """'in-process ode, jitter 0.1 m, 100 seeds' from batch.json as merged into results.json."""
    b = res.get("batch") or {}
    seeds = sorted({c["episodes"] + c.get("failed_runs", 0) for c in cells})
    parts = []
    if b:
        mode = "in-process" if b.get("mode") == "inproc" else "DDS"
        parts.append(f"{mode} {b.get('engine', '?')}")
        parts.append(f"start jitter {b.get('start_jitter_m', 0):g} m")
        if b.get("carry_memory"):
            parts.append(f"memory carried in sequences of {b['carry_memory']}")
    parts.append(("seeds per strategy: " + "/".join(str(s) for s in seeds)) if seeds else "")
    return ", ".join(p for p in parts if p)


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    folder = sys.argv[1]
    with open(os.path.join(folder, "results.json")) as f:
        res = json.load(f)
    names = list(res["strategies"].keys())
    cells = [res["strategies"][n] for n in names]
    fig, (ax1, ax3, ax2) = plt.subplots(1, 3, figsize=(15, 4.8))
    # success_rate is null for a strategy with failed runs only (no herding result): no bar.
    rate = [float("nan") if c["success_rate"] is None else c["success_rate"] for c in cells]
    rates = [100 * r for r in rate]
    lo = [100 * (r - c["wilson95"][0]) for r, c in zip(rate, cells)]
    hi = [100 * (c["wilson95"][1] - r) for r, c in zip(rate, cells)]
    ax1.bar(names, rates, yerr=[lo, hi], capsize=6, color="tab:blue", alpha=0.75)
    for i, (r, c) in enumerate(zip(rates, cells)):
        # Above the bar (and its interval), dark: readable on a 0% bar too.
        label = "no result" if r != r else f"{r:.0f}%"
        top = 0 if r != r else r + hi[i]
        # Degraded results (a tick missing, a controller lost or late) are said on the bar.
        degraded = f"\n{c['degraded']} DEGRADED" if c.get("degraded") else ""
        ax1.text(i, top + 2, f"{label}\nn={c['episodes']}{degraded}", ha="center", va="bottom",
                 color="black", fontsize=8)
    ax1.set_ylim(0, 120)
    ax1.set_ylabel("success rate (%) with 95% Wilson interval")
    ax1.grid(axis="y", alpha=0.3)
    # Partial success: the mean share of the flock in the zone at the end.
    frac, flo, fhi = [], [], []
    for c in cells:
        fe = c.get("fraction_in_zone_at_end") or {}
        m = fe.get("mean")
        frac.append(float("nan") if m is None else 100 * m)
        ci = fe.get("ci95") or [None, None]
        flo.append(0 if m is None or ci[0] is None else 100 * (m - ci[0]))
        fhi.append(0 if m is None or ci[1] is None else 100 * (ci[1] - m))
    ax3.bar(names, frac, yerr=[flo, fhi], capsize=6, color="tab:green", alpha=0.75)
    for i, f in enumerate(frac):
        ax3.text(i, (0 if f != f else f + fhi[i]) + 2, "-" if f != f else f"{f:.0f}%",
                 ha="center", va="bottom", fontsize=8)
    ax3.set_ylim(0, 120)
    ax3.set_ylabel("sheep in the zone at the end (%), mean, 95% interval")
    ax3.grid(axis="y", alpha=0.3)
    data = [c["time_to_herd_s"]["values"] or [float("nan")] for c in cells]
    ax2.boxplot(data, labels=names, showfliers=True)
    ax2.set_ylabel("time to herd (s), successful episodes")
    ax2.grid(axis="y", alpha=0.3)
    for ax in (ax1, ax3, ax2):
        ax.tick_params(axis="x", labelrotation=20)
    fig.suptitle(f"{res.get('scenario', '')}: strategy comparison\n{setting(res, cells)}",
                 fontsize=11)
    for ext in ("png", "svg"):
        path = os.path.join(folder, f"comparison.{ext}")
        fig.savefig(path + ".tmp." + ext, dpi=120, bbox_inches="tight")
        os.replace(path + ".tmp." + ext, path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
