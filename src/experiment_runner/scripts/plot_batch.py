#!/usr/bin/python3
"""Comparison figure of a batch folder written by `experiment_runner batch` / `merge`.

    /usr/bin/python3 install/experiment_runner/lib/experiment_runner/plot_batch.py BATCH_DIR

Reads results.json, writes BATCH_DIR/comparison.{png,svg}: success rate with its 95% Wilson
interval per strategy, and the distribution of time to herd (successful episodes).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    folder = sys.argv[1]
    with open(os.path.join(folder, "results.json")) as f:
        res = json.load(f)
    names = list(res["strategies"].keys())
    cells = [res["strategies"][n] for n in names]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    # success_rate is null for a strategy with failed runs only (no herding result): no bar.
    rate = [float("nan") if c["success_rate"] is None else c["success_rate"] for c in cells]
    rates = [100 * r for r in rate]
    lo = [100 * (r - c["wilson95"][0]) for r, c in zip(rate, cells)]
    hi = [100 * (c["wilson95"][1] - r) for r, c in zip(rate, cells)]
    ax1.bar(names, rates, yerr=[lo, hi], capsize=6, color="tab:blue", alpha=0.75)
    for i, c in enumerate(cells):
        ax1.text(i, 2, f"n={c['episodes']}", ha="center", color="white", fontsize=9)
    ax1.set_ylim(0, 105)
    ax1.set_ylabel("success rate (%) with 95% Wilson interval")
    ax1.grid(axis="y", alpha=0.3)
    data = [c["time_to_herd_s"]["values"] or [float("nan")] for c in cells]
    ax2.boxplot(data, labels=names, showfliers=True)
    ax2.set_ylabel("time to herd (s), successful episodes")
    ax2.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{res.get('scenario', '')}: strategy comparison")
    for ext in ("png", "svg"):
        path = os.path.join(folder, f"comparison.{ext}")
        fig.savefig(path + ".tmp." + ext, dpi=120, bbox_inches="tight")
        os.replace(path + ".tmp." + ext, path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
