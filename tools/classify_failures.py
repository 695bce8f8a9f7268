#!/usr/bin/python3
"""Failure modes of failed episodes: harness_sweep --dump-failures DIR, or a batch's kept ones.

    tools/classify_failures.py DIR [--arena -1.1,1.1,-0.9,0.9]
    tools/classify_failures.py BATCH_OUT [--exits]     (experiment_runner batch --keep failed)

Each harness file is one failed episode: robot positions every 0.25 s and each dog's target
sheep. A batch's episodes are folders <strategy>/seed_<n> with trajectories.csv (every tick,
sampled here every 0.25 s) and summary.json (zone, arena, outcome; successes are skipped).
Over the last 10 s of the episode an episode is counted under every mode that applies:
  stall       a dog moved less than 5 cm while sheep were still out (a force balance)
  dog_wall    a stalled dog stood within 6 cm of a wall (a square robot there cannot turn)
  wall        an outside sheep stayed within 8 cm of one wall and moved less than 10 cm
  corner      an outside sheep stayed within 8 cm of two walls
  wall_chase  an outside sheep ran more than 0.5 m, at least half the time within 12 cm of a
              wall (it flees along the walls ahead of its dog)
  chase       an outside sheep ran more than 0.5 m elsewhere without getting nearer the zone
  unattended  an outside sheep no dog targeted in the last 10 s
  shared      two or more dogs targeted the same sheep most of the last 10 s while another
              outside sheep was unattended
  switching   the dogs changed target more than once per second on average (whole episode)
  slow        sheep still entered the zone in the last 20 % of the episode (more time helps)
  near_zone   an outside sheep ended within 0.1 m of the zone's edge
  gap         ... and within 8 cm of a wall whose distance from the zone's edge is less than
              0.15 m (two dog widths): no dog gets between it and the wall to push it in
  left_zone   a sheep was in the zone and left it again (whole episode; penned sheep flee a
              dog that comes within their flight range, one bringing another sheep in too)
and, as a property of the start rather than of the end, under
  no_room     some sheep had less than its flight range (0.35 m) between it and the wall
              behind it (on the far side from the zone): no dog gets behind it unseen
Prints a count per mode and the episodes of each mode.

    tools/classify_failures.py BATCH_OUT --zone-wall 0.42

splits every episode (successes too; summary.json is enough) by its zone centre's distance to
the nearest wall, nearer than the given metres or not, and prints success in each part.
"""
import argparse
import collections
import csv
import glob
import json
import math
import os
import sys


def load(path):
    with open(path) as f:
        head = f.readline().split()
        zone = tuple(float(v) for v in head[2:5])
        rows = list(csv.DictReader(f))
    frames = collections.OrderedDict()
    for r in rows:
        t = float(r["t_s"])
        frames.setdefault(t, {})[int(r["id"])] = (r["role"], float(r["x_m"]), float(r["y_m"]),
                                                 int(r["target"]))
    return zone, frames


def wall_distance_m(x, y, arena):
    """Distance from (x, y) to the nearest wall of arena (x_min, x_max, y_min, y_max)."""
    x0, x1, y0, y1 = arena
    return min(x - x0, x1 - x, y - y0, y1 - y)


def load_episode(folder):
    """A batch episode folder: (zone, arena, frames) sampled every 0.25 s, or None if a success."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    if summary.get("success") or not os.path.exists(os.path.join(folder, "trajectories.csv")):
        return None  # a success, or a failure the batch did not keep (no --keep failed)
    z, a = summary["zone"], summary["arena"]
    zone = (z["x_m"], z["y_m"], z["radius_m"])
    arena = (a["x_min_m"], a["x_max_m"], a["y_min_m"], a["y_max_m"])
    frames = collections.OrderedDict()
    ids = {}  # robot name -> id: the target column names the sheep
    with open(os.path.join(folder, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            ids.setdefault(r["name"], int(r["id"]))
            t = float(r["time_s"])
            if abs(t / 0.25 - round(t / 0.25)) > 1e-6:
                continue
            target = ids.get(r["target"], -1)
            frames.setdefault(round(t, 2), {})[int(r["id"])] = (r["role"], float(r["x_m"]),
                                                               float(r["y_m"]), target)
    return zone, arena, frames


def classify(path, arena):
    if os.path.isdir(path):
        loaded = load_episode(path)
        if loaded is None:
            return None
        zone, arena, frames = loaded
    else:
        zone, frames = load(path)
    times = list(frames)
    if not times:
        return set()
    t_end = times[-1]
    last = [t for t in times if t >= t_end - 10.0]
    x0, x1, y0, y1 = arena

    def inside(x, y):
        return math.hypot(x - zone[0], y - zone[1]) <= zone[2]

    end = frames[t_end]
    sheep = [i for i, v in end.items() if v[0] == "sheep"]
    dogs = [i for i, v in end.items() if v[0] == "dog"]
    out = [i for i in sheep if not inside(end[i][1], end[i][2])]
    modes = set()
    first = frames[last[0]]
    wall_m = lambda x, y: wall_distance_m(x, y, arena)

    for d in dogs:
        if out and math.hypot(end[d][1] - first[d][1], end[d][2] - first[d][2]) < 0.05:
            modes.add("stall")
            if wall_m(end[d][1], end[d][2]) < 0.06:
                modes.add("dog_wall")

    for s in out:
        walls = [min(frames[t][s][1] - x0, x1 - frames[t][s][1]) < 0.08 for t in last]
        walls_y = [min(frames[t][s][2] - y0, y1 - frames[t][s][2]) < 0.08 for t in last]
        path = sum(math.hypot(frames[b][s][1] - frames[a][s][1], frames[b][s][2] - frames[a][s][2])
                   for a, b in zip(last, last[1:]))
        near_wall = sum(wall_m(frames[t][s][1], frames[t][s][2]) < 0.12 for t in last)
        gain = (math.hypot(first[s][1] - zone[0], first[s][2] - zone[1]) -
                math.hypot(end[s][1] - zone[0], end[s][2] - zone[1]))
        if all(a and b for a, b in zip(walls, walls_y)):
            modes.add("corner")
        elif all(a or b for a, b in zip(walls, walls_y)) and path < 0.1:
            modes.add("wall")
        elif path > 0.5 and near_wall >= 0.5 * len(last):
            modes.add("wall_chase")
        elif path > 0.5 and gain < 0.05:
            modes.add("chase")
        d_edge = math.hypot(end[s][1] - zone[0], end[s][2] - zone[1]) - zone[2]
        if d_edge < 0.1:
            modes.add("near_zone")
            # The zone's edge to each wall the sheep stands against (within 8 cm).
            x, y = end[s][1], end[s][2]
            gaps = [(x - x0, zone[0] - zone[2] - x0), (x1 - x, x1 - zone[0] - zone[2]),
                    (y - y0, zone[1] - zone[2] - y0), (y1 - y, y1 - zone[1] - zone[2])]
            if any(to_wall < 0.08 and edge_to_wall < 0.15 for to_wall, edge_to_wall in gaps):
                modes.add("gap")
    targeted = collections.Counter()
    for t in last:
        for d in dogs:
            targeted[frames[t][d][3]] += 1
    unattended = [s for s in out if targeted[s] == 0]
    if unattended:
        modes.add("unattended")
        for t_id, n in targeted.items():
            if t_id in out and n > 1.5 * len(last):
                modes.add("shared")
    switches = 0
    prev = None
    for t in times:
        cur = tuple(frames[t][d][3] for d in dogs)
        if prev is not None:
            switches += sum(a != b for a, b in zip(cur, prev))
        prev = cur
    if switches > max(1.0, t_end):
        modes.add("switching")
    start = frames[times[0]]
    for s in sheep:
        x, y = start[s][1], start[s][2]
        u = (x - zone[0], y - zone[1])
        n = math.hypot(*u) or 1.0
        bx, by = x + 0.35 * u[0] / n, y + 0.35 * u[1] / n
        if not (x0 < bx < x1 and y0 < by < y1):
            modes.add("no_room")
    late = [t for t in times if t >= 0.8 * t_end]
    count = lambda t: sum(inside(frames[t][s][1], frames[t][s][2]) for s in sheep)
    if late and count(late[-1]) > count(late[0]):
        modes.add("slow")
    for s in sheep:
        was_in = False
        for t in times:
            now_in = inside(frames[t][s][1], frames[t][s][2])
            if was_in and not now_in:
                modes.add("left_zone")
            was_in = now_in
    return modes


def exit_causes(folder):
    """Who scared each sheep out of the zone: for every sheep_left_zone event of a kept
    episode, the dog nearest the sheep 0.5 s before, as one of: its_driver (the dog targeting
    it), bringing_in (a dog whose own target is within the zone radius + 0.4 m of the centre),
    passing (a dog with a target further out), waiting (a dog with none), each with
    "_from_zone" when that dog stood in the zone; no_dog_near (none within 0.35 m)."""
    causes = collections.Counter()
    if not os.path.exists(os.path.join(folder, "trajectories.csv")):
        return causes
    with open(os.path.join(folder, "summary.json")) as f:
        z = json.load(f)["zone"]
    with open(os.path.join(folder, "events.jsonl")) as f:
        events = [json.loads(line) for line in f if line.strip()]
    exits = [(e["time_s"], e["detail"]["sheep"]) for e in events if e["kind"] == "sheep_left_zone"]
    if not exits:
        return causes
    rows = collections.defaultdict(dict)
    with open(os.path.join(folder, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            rows[round(float(r["time_s"]), 2)][r["name"]] = r
    pos = lambda r: (float(r["x_m"]), float(r["y_m"]))
    from_zone = lambda p: math.hypot(p[0] - z["x_m"], p[1] - z["y_m"])
    for t, sheep in exits:
        frame = rows.get(round(t - 0.5, 2)) or rows.get(round(t, 2))
        if not frame or sheep not in frame:
            continue
        sx, sy = pos(frame[sheep])
        dogs = [r for r in frame.values() if r["role"] == "dog"]
        if not dogs:
            continue
        near = min(dogs, key=lambda r: math.hypot(pos(r)[0] - sx, pos(r)[1] - sy))
        if near["target"] == sheep:
            causes["its_driver"] += 1
            continue
        if math.hypot(pos(near)[0] - sx, pos(near)[1] - sy) >= 0.35:
            causes["no_dog_near"] += 1
            continue
        target = frame.get(near["target"]) if near["target"] else None
        if target is None:
            kind = "waiting"
        elif from_zone(pos(target)) < z["radius_m"] + 0.4:
            kind = "bringing_in"
        else:
            kind = "passing"
        causes[kind + ("_from_zone" if from_zone(pos(near)) < z["radius_m"] else "")] += 1
    return causes


def zone_wall_split(named, within_m):
    """Per strategy: [episodes, successes] with the zone centre nearer a wall than within_m, and
    not; and the episode folders not counted: no zone or arena in summary.json, or an episode
    that did not finish (outcome interrupted or error)."""
    split = collections.defaultdict(lambda: {True: [0, 0], False: [0, 0]})
    unreadable = []
    for name, f in named:
        if not os.path.isdir(f):
            continue
        with open(os.path.join(f, "summary.json")) as fh:
            summary = json.load(fh)
        z, a = summary.get("zone"), summary.get("arena")
        if not isinstance(z, dict) or not isinstance(a, dict):
            unreadable.append((f, "no zone or arena"))
            continue
        if summary.get("outcome") in ("interrupted", "error"):
            unreadable.append((f, f"outcome {summary['outcome']}"))
            continue
        bounds = (a["x_min_m"], a["x_max_m"], a["y_min_m"], a["y_max_m"])
        near = wall_distance_m(z["x_m"], z["y_m"], bounds) < within_m
        part = split[name.rsplit("_", 1)[0]][near]
        part[0] += 1
        part[1] += bool(summary.get("success"))
    return split, unreadable


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--exits", action="store_true",
                    help="also attribute every exit of a sheep from the zone (batch episodes)")
    ap.add_argument("--arena", default="-1.1,1.1,-0.9,0.9")
    ap.add_argument("--zone-wall", type=float, metavar="M",
                    help="split all episodes by the zone centre's distance to a wall (< M or not)")
    a = ap.parse_args()
    if a.zone_wall is not None and not a.zone_wall > 0:
        ap.error(f"--zone-wall: expected a distance in metres > 0, got {a.zone_wall}")
    arena = tuple(float(v) for v in a.arena.split(","))
    if os.path.isdir(os.path.join(a.dir, "episodes")):
        a.dir = os.path.join(a.dir, "episodes")  # a batch's output folder
    files = sorted(glob.glob(os.path.join(a.dir, "*.csv")))
    # A batch's episodes folder: <strategy>/seed_<n>/ named "<strategy>_<n>" below.
    episodes = sorted(glob.glob(os.path.join(a.dir, "*", "seed_*", "summary.json")))
    named = [(os.path.basename(f)[:-4], f) for f in files]
    for e in episodes:
        folder = os.path.dirname(e)
        strategy = os.path.basename(os.path.dirname(folder))
        named.append((f"{strategy}_{os.path.basename(folder)[5:]}", folder))
    if not named:
        sys.exit(f"classify_failures: no *.csv and no <strategy>/seed_<n>/summary.json in {a.dir}")
    if a.zone_wall is not None:
        split, unreadable = zone_wall_split(named, a.zone_wall)
        for f, why in unreadable:
            print(f"classify_failures: {f}/summary.json: {why}, not counted")
        for group, part in sorted(split.items()):
            for near, label in ((True, f"zone centre < {a.zone_wall} m from a wall"),
                                (False, f"zone centre >= {a.zone_wall} m from every wall")):
                n, ok = part[near]
                rate = f"{100.0 * ok / n:.0f}%" if n else "-"
                print(f"{group}: {label}: {n} episodes, {ok} herded ({rate})")
        return
    by_group = collections.defaultdict(lambda: collections.defaultdict(list))
    totals = collections.Counter()
    for name, f in named:
        group = name.rsplit("_", 1)[0]
        modes = classify(f, arena)
        if modes is None:
            continue  # a kept success (--keep all) or an episode without trajectories
        totals[group] += 1
        modes = modes or {"other"}
        for m in modes:
            by_group[group][m].append(name.rsplit("_", 1)[1])
    if not totals:
        print(f"classify_failures: no failed episode with trajectories in {a.dir} "
              "(a batch keeps them with --keep failed)")
    if a.exits:
        causes = collections.Counter()
        for name, f in named:
            if os.path.isdir(f):
                causes.update(exit_causes(f))
        print(f"exits from the zone: {sum(causes.values())}: " +
              ", ".join(f"{k} {v}" for k, v in causes.most_common()))
    for group in sorted(by_group):
        print(f"{group}: {totals[group]} failed")
        for m, runs in sorted(by_group[group].items(), key=lambda kv: -len(kv[1])):
            print(f"  {m:11s} {len(runs):3d}  runs {' '.join(sorted(runs, key=int)[:12])}")


if __name__ == "__main__":
    main()
