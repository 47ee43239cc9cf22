#!/usr/bin/env python3
"""Markdown tables of a `qplan bench` summary.json (standard library only).

Usage: bench_tables.py SUMMARY.json [--sets a,b,...] [--planners x,y,...]
                       [--what success|time|replans]

success: success rate and, in brackets, the mean path ratio over successes;
time: median / p95 milliseconds per query; replans: mean re-plans and the
share of time in global planning. Rows are the planners (all, sorted, or
--planners in that order), columns the task sets (all, or --sets); "" where a
planner did not run on a set.
"""
import argparse
import json
import sys


def fmt(v, digits):
    return "-" if v is None else f"{v:.{digits}f}"


def cell(p, what):
    if what == "success":
        ratio = p.get("mean_length_ratio")
        return f"{100 * p['success_rate']:.1f}% ({fmt(ratio, 2)})"
    if what == "time":
        return f"{p['median_time_ms']:.2f} / {p['p95_time_ms']:.2f}"
    replans = p.get("mean_replans")
    share = p.get("global_planning_time_share")
    return "" if replans is None else f"{replans:.2f} / {fmt(share, 2)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("summary")
    ap.add_argument("--sets", default="")
    ap.add_argument("--planners", default="")
    ap.add_argument("--what", choices=["success", "time", "replans"], default="success")
    args = ap.parse_args()
    with open(args.summary) as f:
        summary = json.load(f)
    task_sets = summary["task_sets"]
    sets = [s for s in args.sets.split(",") if s] or list(task_sets)
    for s in sets:
        if s not in task_sets:
            sys.exit(f"bench_tables.py: no task set '{s}' in {args.summary}")
    planners = [p for p in args.planners.split(",") if p]
    if not planners:
        for s in sets:
            for name in task_sets[s]["planners"]:
                if name not in planners:
                    planners.append(name)
    print("| planner | " + " | ".join(sets) + " |")
    print("|---" * (len(sets) + 1) + "|")
    for name in planners:
        row = [cell(task_sets[s]["planners"][name], args.what)
               if name in task_sets[s]["planners"] else "" for s in sets]
        print(f"| {name} | " + " | ".join(row) + " |")
    if args.what == "success":
        row = []
        for s in sets:
            t = task_sets[s]
            row.append(f"{100 * t['three_action_drivable'] / t['tasks']:.1f}%")
        print("| *three-action ceiling* | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
