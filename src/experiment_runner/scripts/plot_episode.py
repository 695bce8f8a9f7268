#!/usr/bin/python3
"""Figures of one episode folder written by `experiment_runner run`.

    /usr/bin/python3 install/experiment_runner/lib/experiment_runner/plot_episode.py RESULTS_DIR

Reads summary.json and trajectories.csv, writes RESULTS_DIR/figures/:
  trajectories.{png,svg}  paths of every robot in the arena with the safety zone (paper Fig. 8)
  episode.{png,svg}       distance of each sheep to the zone, each dog's target sheep and the
                          T1/T2 phases over time (paper Fig. 9's episode analysis)
Needs only Debian's python3-matplotlib.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402


def load(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    tracks = {}
    with open(os.path.join(folder, "trajectories.csv")) as f:
        for row in csv.DictReader(f):
            t = tracks.setdefault(row["name"], {"role": row["role"], "t": [], "x": [], "y": [],
                                                "target": [], "in_zone": []})
            t["t"].append(float(row["time_s"]))
            t["x"].append(float(row["x_m"]))
            t["y"].append(float(row["y_m"]))
            t["target"].append(row["target"])
            t["in_zone"].append(row["in_zone"] == "1")
    return summary, tracks


def save(fig, folder, name):
    out = os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    for ext in ("png", "svg"):
        path = os.path.join(out, f"{name}.{ext}")
        tmp = path + ".tmp." + ext
        fig.savefig(tmp, dpi=130, bbox_inches="tight")
        os.replace(tmp, path)
    plt.close(fig)


def title(summary):
    herd = summary.get("time_to_herd_s")
    result = f"herded in {herd:.1f} s" if herd is not None else summary["outcome"].replace("_", " ")
    return f"{summary['scenario']} - {summary['strategy']}, seed {summary['seed']}: {result}"


def plot_trajectories(summary, tracks, folder):
    a, z = summary["arena"], summary["zone"]
    fig, ax = plt.subplots(figsize=(8, 6.8))
    ax.add_patch(Rectangle((a["x_min_m"], a["y_min_m"]), a["x_max_m"] - a["x_min_m"],
                           a["y_max_m"] - a["y_min_m"], fill=False, lw=2, color="black"))
    ax.add_patch(Circle((z["x_m"], z["y_m"]), z["radius_m"], color="tab:green", alpha=0.2,
                        label="safety zone"))
    n = max(1, len(tracks))
    # Distinct warm colours for dogs, cool ones for sheep (many sheep: a blue ramp).
    warm = ["tab:red", "tab:orange", "tab:brown", "tab:pink", "gold", "darkred", "coral", "olive"]
    cool = ["tab:blue", "tab:cyan", "tab:green", "tab:purple", "navy", "teal"]
    dog_colors = [warm[i % len(warm)] for i in range(n)]
    sheep_colors = (cool * n)[:n] if n <= 12 else list(plt.cm.Blues([0.4 + 0.55 * i / n for i in range(n)]))
    many = sum(1 for t in tracks.values() if t["role"] == "sheep") > 8
    di = si = 0
    for name, t in sorted(tracks.items()):
        dog = t["role"] == "dog"
        color = dog_colors[di] if dog else sheep_colors[si]
        di, si = (di + 1, si) if dog else (di, si + 1)
        ax.plot(t["x"], t["y"], "-" if dog else "--", color=color, lw=1.6 if dog else 1.2,
                label=None if (many and not dog) else name)
        ax.plot(t["x"][0], t["y"][0], "o" if dog else "s", color=color, ms=7, mfc="white")
        ax.plot(t["x"][-1], t["y"][-1], "o" if dog else "s", color=color, ms=7)
        if not many or dog:
            ax.annotate(name, (t["x"][0], t["y"][0]), textcoords="offset points", xytext=(6, 6),
                        fontsize=9, color=color)
    ax.set_aspect("equal")
    ax.set_xlim(a["x_min_m"] - 0.05, a["x_max_m"] + 0.05)
    ax.set_ylim(a["y_min_m"] - 0.05, a["y_max_m"] + 0.05)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Trajectories (open marker: start, filled: end)\n" + title(summary), fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0)
    ax.grid(alpha=0.3)
    save(fig, folder, "trajectories")


def plot_episode(summary, tracks, folder):
    z = summary["zone"]
    dogs = [n for n, t in sorted(tracks.items()) if t["role"] == "dog"]
    sheep = [n for n, t in sorted(tracks.items()) if t["role"] == "sheep"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True,
                                   gridspec_kw={"height_ratios": [2, 1]})
    phase_colors = {"T1": "tab:orange", "T2": "tab:purple", "done": "tab:green"}
    for ax in (ax1, ax2):
        for p in summary.get("phases", []):
            ax.axvspan(p["start_s"], p["end_s"], color=phase_colors.get(p["phase"], "grey"),
                       alpha=0.12, lw=0)
    for p in summary.get("phases", []):
        if p["end_s"] - p["start_s"] > 0.02 * max(1e-9, summary["sim_time_s"]):
            ax1.text((p["start_s"] + p["end_s"]) / 2, 1.0, p["phase"], ha="center", va="bottom",
                     transform=ax1.get_xaxis_transform(), fontsize=10, fontweight="bold",
                     color=phase_colors.get(p["phase"], "grey"))
    for name in sheep[:12]:
        t = tracks[name]
        d = [max(0.0, ((x - z["x_m"]) ** 2 + (y - z["y_m"]) ** 2) ** 0.5 - z["radius_m"])
             for x, y in zip(t["x"], t["y"])]
        ax1.plot(t["t"], d, label=name)
        entry = summary["sheep"].get(name, {}).get("first_entry_s")
        if entry is not None:
            ax1.axvline(entry, ls=":", color="grey", lw=0.8)
    ax1.set_ylabel("sheep distance to zone (m)")
    ax1.legend(fontsize=8, loc="upper right")
    ax1.grid(alpha=0.3)
    ax1.set_title("Episode analysis: " + title(summary), fontsize=10, pad=16)
    # Which sheep each dog chases (allocation level).
    labels = {s: i for i, s in enumerate(sheep)}
    for k, name in enumerate(dogs[:8]):
        t = tracks[name]
        ys = [labels.get(g) if g else None for g in t["target"]]
        ax2.plot(t["t"], [y + 0.08 * (k - len(dogs) / 2) if y is not None else float("nan")
                          for y in ys], lw=3, label=f"{name} chases")
    ax2.set_yticks(range(len(sheep)))
    ax2.set_yticklabels(sheep if len(sheep) <= 12 else [""] * len(sheep))
    ax2.set_ylabel("target sheep")
    ax2.set_xlabel("time (s)   [T1: each dog chases one sheep, T2: dogs cooperate]")
    ax2.legend(fontsize=8, loc="upper right")
    ax2.grid(alpha=0.3)
    save(fig, folder, "episode")


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    summary, tracks = load(sys.argv[1])
    plot_trajectories(summary, tracks, sys.argv[1])
    plot_episode(summary, tracks, sys.argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
