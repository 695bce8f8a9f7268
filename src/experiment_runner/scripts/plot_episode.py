#!/usr/bin/python3
"""Figures of one episode folder written by `experiment_runner run`.

    /usr/bin/python3 install/experiment_runner/lib/experiment_runner/plot_episode.py RESULTS_DIR

Reads summary.json and trajectories.csv, writes RESULTS_DIR/figures/:
  trajectories.{png,svg}  paths of every robot in the arena with the safety zone (paper Fig. 8)
  episode.{png,svg}       distance of each sheep to the zone, each dog's target sheep and the
                          T1/T2 phases over time (paper Fig. 9's episode analysis); beyond 8
                          robots the share of the flock in the zone over time and a per-dog
                          allocation chart instead (one phase band per flicker is unreadable)
Robots are listed in numeric order (D2 before D10); sheep are labelled in the trajectories.
Needs only Debian's python3-matplotlib.
"""
import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402


def natural(name):
    """Sort key: 'S10' after 'S9'."""
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name)]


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
    if summary.get("degraded"):
        # Not a plain result (a tick missing from the record, a controller lost or late).
        why = ", ".join(summary.get("degraded_by", [])) or "faults"
        result += f" - DEGRADED ({why})"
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
    for name, t in sorted(tracks.items(), key=lambda kv: natural(kv[0])):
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
        else:  # a flock: each sheep's number at its end, small, so every one can be found
            ax.annotate(re.sub(r"\D", "", name) or name, (t["x"][-1], t["y"][-1]),
                        textcoords="offset points", xytext=(3, 3), fontsize=5, color="navy")
    if many:
        ax.plot([], [], "--s", color=sheep_colors[0], mfc="white",
                label=f"{si} sheep (number at the end)")
    ax.set_aspect("equal")
    ax.set_xlim(a["x_min_m"] - 0.05, a["x_max_m"] + 0.05)
    ax.set_ylim(a["y_min_m"] - 0.05, a["y_max_m"] + 0.05)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Trajectories (open marker: start, filled: end)\n" + title(summary), fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0)
    ax.grid(alpha=0.3)
    save(fig, folder, "trajectories")


def plot_episode_at_scale(summary, tracks, dogs, sheep, folder):
    """Beyond 8 robots: the flock's share in the zone over time, and per dog which sheep it
    chased when (one row per dog, one colour per sheep, its number on long stretches)."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 3 + 0.35 * len(dogs) + 3), sharex=True,
                                   gridspec_kw={"height_ratios": [1.3, max(1.0, 0.25 * len(dogs))]})
    times = tracks[sheep[0]]["t"]
    inside = [sum(1 for n in sheep if i < len(tracks[n]["in_zone"]) and tracks[n]["in_zone"][i])
              for i in range(len(times))]
    ax1.plot(times, [100.0 * k / len(sheep) for k in inside], color="tab:green", lw=1.5)
    reach = summary.get("time_to_fraction_s", {})
    for level in ("50", "90", "100"):
        ax1.axhline(float(level), ls=":", color="grey", lw=0.8)
        if reach.get(level) is not None:
            ax1.plot([reach[level]], [float(level)], "o", color="tab:green")
            ax1.annotate(f"{level}% at {reach[level]:.1f} s", (reach[level], float(level)),
                         textcoords="offset points", xytext=(4, -12), fontsize=8)
    ax1.set_ylim(0, 105)
    ax1.set_ylabel(f"sheep in the zone (% of {len(sheep)})")
    ax1.grid(alpha=0.3)
    ax1.set_title("Episode analysis: " + title(summary), fontsize=10)
    index = {s: i for i, s in enumerate(sheep)}
    cmap = plt.cm.tab20
    for row, name in enumerate(dogs):
        t = tracks[name]
        start = 0
        for i in range(1, len(t["t"]) + 1):
            if i < len(t["t"]) and t["target"][i] == t["target"][start]:
                continue
            target = t["target"][start]
            if target:
                t0, t1 = t["t"][start], t["t"][i - 1]
                ax2.broken_barh([(t0, max(t1 - t0, 0.02))], (row - 0.4, 0.8),
                                color=cmap(index.get(target, 0) % 20))
                if t1 - t0 > 0.04 * max(1e-9, summary["sim_time_s"]):
                    ax2.text((t0 + t1) / 2, row, re.sub(r"\D", "", target) or target,
                             ha="center", va="center", fontsize=6)
            start = i
    switches = summary.get("dogs", {})
    ax2.set_yticks(range(len(dogs)))
    ax2.set_yticklabels([f"{d} ({switches.get(d, {}).get('allocation_switches', 0)} sw.)"
                         for d in dogs], fontsize=8)
    ax2.set_ylim(-0.6, len(dogs) - 0.4)
    ax2.invert_yaxis()
    ax2.set_ylabel("target sheep per dog")
    ax2.set_xlabel("time (s)   [bar colour and number: the sheep the dog chases]")
    ax2.grid(axis="x", alpha=0.3)
    save(fig, folder, "episode")


def plot_episode(summary, tracks, folder):
    z = summary["zone"]
    dogs = sorted((n for n, t in tracks.items() if t["role"] == "dog"), key=natural)
    sheep = sorted((n for n, t in tracks.items() if t["role"] == "sheep"), key=natural)
    if len(dogs) + len(sheep) > 8 and sheep:
        plot_episode_at_scale(summary, tracks, dogs, sheep, folder)
        return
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
