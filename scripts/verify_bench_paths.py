#!/usr/bin/env python3
"""Replays every claimed success of a `qplan bench` path dump, without qplan.

Usage: verify_bench_paths.py runs/bench/paths.jsonl.gz [--quiet]
       verify_bench_paths.py runs/plan/path.json [--quiet]

A `.jsonl` / `.jsonl.gz` file holds one run per line (qplan bench); a `.json`
file holds one run as a single JSON object (qplan plan's path.json, which has
the same fields and more).

Each line holds one run: the map (rows, row 0 = y 0, '@' occupied), its
resolution and origin, the robot radius, start, goal, goal tolerance, the
path (x, y points, map units) and whether the planner claimed success.

A claimed success is valid when the path starts at the start, ends within the
goal tolerance of the goal, and every segment keeps the robot's circle clear
of every occupied cell and of the outside of the map. The check is exact
(segment-to-rectangle distances), stricter than a sampled collision check.
Exits 1 if any claimed success is invalid. Standard library only.
"""
import gzip
import json
import math
import sys

EPS = 1e-9


def seg_seg_distance(p, q, a, b):
    def orient(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])

    def point_seg(pt, s0, s1):
        dx, dy = s1[0] - s0[0], s1[1] - s0[1]
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((pt[0] - s0[0]) * dx + (pt[1] - s0[1]) * dy) / length2))
        return math.hypot(pt[0] - (s0[0] + t * dx), pt[1] - (s0[1] + t * dy))

    o1, o2, o3, o4 = orient(p, q, a), orient(p, q, b), orient(a, b, p), orient(a, b, q)
    if ((o1 > 0) != (o2 > 0)) and ((o3 > 0) != (o4 > 0)) and o1 * o2 < 0 and o3 * o4 < 0:
        return 0.0
    return min(point_seg(p, a, b), point_seg(q, a, b), point_seg(a, p, q), point_seg(b, p, q))


def seg_rect_distance(p, q, x0, y0, x1, y1):
    def inside(pt):
        return x0 <= pt[0] <= x1 and y0 <= pt[1] <= y1

    if inside(p) or inside(q):
        return 0.0
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return min(seg_seg_distance(p, q, corners[i], corners[(i + 1) % 4]) for i in range(4))


def check_run(run):
    """Returns None when the claimed success replays, else the reason."""
    rows = run["map"]
    res = run["resolution"]
    ox, oy = run["origin"]
    r = run["robot_radius"]
    height, width = len(rows), len(rows[0])
    path = run["path"]
    if not path:
        return "empty path"
    if math.hypot(path[0][0] - run["start"][0], path[0][1] - run["start"][1]) > EPS:
        return "the path does not start at the start"
    if math.hypot(path[-1][0] - run["goal"][0], path[-1][1] - run["goal"][1]) > run["goal_tolerance"] + EPS:
        return "the path ends %.3f from the goal" % math.hypot(path[-1][0] - run["goal"][0], path[-1][1] - run["goal"][1])
    xmin, ymin, xmax, ymax = ox, oy, ox + width * res, oy + height * res
    for i in range(1, len(path)):
        p, q = path[i - 1], path[i]
        for pt in (p, q):
            if not (xmin + r - EPS <= pt[0] <= xmax - r + EPS and ymin + r - EPS <= pt[1] <= ymax - r + EPS):
                return "segment %d leaves the map" % i
        cx0 = max(0, int(math.floor((min(p[0], q[0]) - r - ox) / res)) - 1)
        cx1 = min(width - 1, int(math.floor((max(p[0], q[0]) + r - ox) / res)) + 1)
        cy0 = max(0, int(math.floor((min(p[1], q[1]) - r - oy) / res)) - 1)
        cy1 = min(height - 1, int(math.floor((max(p[1], q[1]) + r - oy) / res)) + 1)
        for cy in range(cy0, cy1 + 1):
            row = rows[cy]
            for cx in range(cx0, cx1 + 1):
                if row[cx] != "@":
                    continue
                d = seg_rect_distance(p, q, ox + cx * res, oy + cy * res, ox + (cx + 1) * res, oy + (cy + 1) * res)
                if d < r - 1e-6:
                    return "segment %d passes %.4f from occupied cell (%d, %d), radius %.3f" % (i, d, cx, cy, r)
    return None


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    quiet = "--quiet" in argv
    opener = gzip.open if argv[1].endswith(".gz") else open
    claimed = valid = 0
    per_planner = {}
    with opener(argv[1], "rt") as f:
        runs = [json.load(f)] if argv[1].endswith(".json") else (json.loads(line) for line in f)
        for n, run in enumerate(runs, 1):
            if not run["success"]:
                continue
            claimed += 1
            key = run["planner"]
            stats = per_planner.setdefault(key, [0, 0])
            stats[0] += 1
            reason = check_run(run)
            if reason is None:
                valid += 1
                stats[1] += 1
            elif not quiet:
                print("line %d: %s task %s %s: %s" % (n, run["task_set"], run["task"], key, reason))
    for key, (c, v) in sorted(per_planner.items()):
        print("%-20s %6d claimed successes, %6d replay" % (key, c, v))
    print("%d of %d claimed successes replay" % (valid, claimed))
    return 0 if valid == claimed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
