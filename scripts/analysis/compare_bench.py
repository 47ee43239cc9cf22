#!/usr/bin/env python3
"""Compare two `qplan bench` results.csv files (plain or .gz), timings aside.

Usage: compare_bench.py A.csv[.gz] B.csv[.gz] [--deterministic P1,P2,...]

For each planner, counts the runs (task set, task) whose row is identical in
both files once the timing columns (time_s, global_planning_time_s,
execution_time_s) are dropped, and prints one line per planner. Exits 0 when
both files hold the same runs (the same (task set, task, planner) keys) and
every planner named in --deterministic has every row identical; 1 otherwise;
2 on unusable input. Used to check that `qplan bench --shard` + `qplan merge`
reproduces a single-process bench (docs/scale-out.md). Standard library only.
"""
import csv
import gzip
import sys

TIMING = {"time_s", "global_planning_time_s", "execution_time_s"}


def load(path):
    opener = gzip.open if path.endswith(".gz") else open
    try:
        with opener(path, "rt", newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames is None or "planner" not in reader.fieldnames:
                raise ValueError("no results.csv header")
            rows = {}
            for line, row in enumerate(reader, start=2):
                key = (row["task_set"], row["task"], row["planner"])
                if key in rows:
                    raise ValueError("line %d: run %s given twice" % (line, key))
                rows[key] = tuple((k, v) for k, v in row.items() if k not in TIMING)
            return rows
    except (OSError, ValueError, KeyError, csv.Error) as e:
        print("compare_bench: %s: %s" % (path, e), file=sys.stderr)
        sys.exit(2)


def main(argv):
    args, deterministic, rest = [], [], list(argv[1:])
    while rest:
        a = rest.pop(0)
        if a == "--deterministic" and rest:
            a = "--deterministic=" + rest.pop(0)
        if a.startswith("--deterministic="):
            deterministic += [p for p in a.split("=", 1)[1].split(",") if p]
        elif a.startswith("-"):
            print("compare_bench: unknown option %s\n%s" % (a, __doc__), file=sys.stderr)
            return 2
        else:
            args.append(a)
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    a, b = load(args[0]), load(args[1])
    ok = True
    if set(a) != set(b):
        print("the runs differ: %d only in %s, %d only in %s"
              % (len(set(a) - set(b)), args[0], len(set(b) - set(a)), args[1]))
        ok = False
    print("%d runs in %s, %d in %s" % (len(a), args[0], len(b), args[1]))
    planners = sorted({k[2] for k in a} | {k[2] for k in b})
    for p in planners:
        keys = [k for k in a if k[2] == p and k in b]
        same = sum(1 for k in keys if a[k] == b[k])
        mark = "identical" if same == len(keys) else "differs"
        print("%-40s %6d of %6d runs identical (timings aside): %s" % (p, same, len(keys), mark))
        if p in deterministic and same != len(keys):
            ok = False
    for p in deterministic:
        if p not in planners:
            print("compare_bench: --deterministic names %s, which neither file has" % p,
                  file=sys.stderr)
            return 2
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
