#!/usr/bin/python3
"""Reproduction report for one or more `qplan curriculum` output directories.

Usage
-----
    /usr/bin/python3 scripts/report/make_report.py DIR [DIR ...] [--out REPORT_DIR]

Each DIR is the output of one `qplan curriculum CONFIG --out DIR` run (one
config set, e.g. the paper-faithful `configs/paper/` and qplan's recommended
`configs/qplan/`).  All sets given are reported side by side in the same tables
and figures: both are always reported, never one alone.

Writes (REPORT_DIR defaults to the first DIR):

    REPORT_DIR/report.md          the report; every path in it is relative,
                                  so the folder can be committed and read on
                                  GitHub as it is
    REPORT_DIR/figures/curve_<stage>.png
                                  greedy evaluation success after each round
                                  of parameter update, every set x algorithm
                                  (the counterparts of the paper's Figures 6,
                                  9, 12 and 15)
    REPORT_DIR/figures/paths_<stage>.png
                                  one test task per set (map, start with its
                                  heading, goal) with every algorithm's path
                                  on it (the counterparts of Figures 7, 10, 13
                                  and 16)

Only the Python standard library and matplotlib (Agg backend) are used; run it
with Debian's interpreter, /usr/bin/python3, which has python3-matplotlib.

Input, per DIR (the layout written by `qplan curriculum`)
----------------------------------------------------------
    DIR/curriculum.json   name, config, command, seed, algorithms, stages
                          [{name, parent, config (opt.)}], paper {stage: {algorithm:
                          {success, text}}}, runs [{algorithm, stage, dir,
                          train_wall_seconds}], total_wall_seconds {algorithm}
    DIR/<run dir>/summary.json           rounds, train_wall_seconds,
                          best_round, test {episodes, success_rate,
                          success_ci95, collision_rate, truncation_rate,
                          deadlock_rate, path_length_mean, path_ratio_mean,
                          and optionally path_steps_mean, path_ratio_max,
                          path_steps_ratio_mean, wall_seconds}
    DIR/<run dir>/metrics.csv            round, learn_calls, env_steps,
                          episodes, the learner's progress values (e.g.
                          exploitation_rate), eval_success_rate, mean_loss,
                          wall_seconds (one row per round)
    DIR/<run dir>/test_episodes.jsonl.gz one JSON object per test episode:
                          seed, map, corner_cutting, start, goal, actions,
                          poses, outcome, path_length, optimal_length (opt.)

Every (algorithm, stage) pair declared in curriculum.json must have a run.
Keys the report shows are required; path_length_mean / path_ratio_mean may be
null (no successful episode; with success_rate 0 all path means are shown as
"—" whatever their value); best_round <= 0 means "no best-round selection".
A curriculum.json that lacks a run or an algorithm's total_wall_seconds (an
unfinished curriculum) is an error, not a partial report.  Anything missing or malformed stops the script
with exit status 2 and a message naming the file and the key (or line); the
report is written to temporary files and renamed into place only once every
figure has been drawn, so a failed run never leaves a half-written report.
Soft inconsistencies (the dump disagreeing with summary.json, a Wilson
interval that does not match the rate, ...) are printed as warnings and listed
in the report's "Consistency checks" section.

How the example task of a path figure is chosen
-----------------------------------------------
Deterministically, per stage.  The "primary" algorithm is double_bp_q (or the
first algorithm listed when there is none).  Candidates are the test seeds
present in every algorithm's dump of that stage; a seed names the same task
(map, start, goal) in every run of one stage, and the script checks that.
Candidates are ranked by

  1. the primary algorithm succeeded on it;
  2. the number of occupied cells whose centre lies within 1 cell of the
     straight segment from the start centre to the goal centre (more first:
     the straight line is blocked or grazed, so avoidance is visible);
  3. the straight-line distance from start to goal (longer first);
  4. the seed (smaller first).

When several sets are given, a task that the primary algorithm solved in
every set is preferred (tasks are matched across sets by content: map, start,
goal and corner rule, whatever their seeds; the best one by 2-4 is taken), so
the subplots compare the sets on one task; otherwise each set gets its own
best task.  The other algorithms are drawn on the same seed whatever their
outcome, which the legend states.

Plots use y up (origin lower left): cell (x, y) covers [x, x+1) x [y, y+1);
headings are multiples of 45 degrees, 0 = +x, counter-clockwise.

Example
-------
    build/release/bin/qplan curriculum configs/paper/curriculum.yaml --out runs/cur-paper
    build/release/bin/qplan curriculum configs/qplan/curriculum.yaml --out runs/cur-qplan
    /usr/bin/python3 scripts/report/make_report.py runs/cur-paper runs/cur-qplan \\
        --out docs/results/curriculum

Tests: /usr/bin/python3 -m unittest discover -s tests/report   (from the repo root)
"""

import argparse
import csv
import gzip
import json
import math
import os
import re
import shlex
import shutil
import sys
import tempfile
import zlib

PRIMARY_ALGORITHM = "double_bp_q"
OUTCOMES = ("success", "collision", "truncated", "deadlock")
# The columns every metrics.csv has; the learner's progress values (e.g.
# exploitation_rate; `epsilon` in runs of qplan before plugin ABI 4) sit
# between episodes and eval_success_rate and are not required.
METRICS_COLUMNS = ("round", "learn_calls", "env_steps", "episodes",
                   "eval_success_rate", "mean_loss", "wall_seconds")
WILSON_Z = 1.959963984540054
HEADING_DX = (1, 1, 0, -1, -1, -1, 0, 1)
HEADING_DY = (0, 1, 1, 1, 0, -1, -1, -1)
NEAR_LINE = 1.0  # cells: an obstacle centre this close to the straight segment counts

# The paper's tables and figures for the stage names of its curriculum (paper §5).
PAPER_REFS = {
    "empty": {"table": "Table 2", "curve": "Figure 6", "paths": "Figure 7"},
    "sparse": {"table": "Table 3", "curve": "Figure 9", "paths": "Figure 10"},
    "dense": {"table": "Table 4", "curve": "Figure 12", "paths": "Figure 13"},
    "special": {"table": "Table 5", "curve": "Figure 15", "paths": "Figure 16"},
}
ALGORITHM_NAMES = {
    "double_bp_q": "Double BP Q",
    "double_q_tabular": "tabular Double Q",
}
COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
LINESTYLES = ("-", "--", ":", "-.")


class InputError(Exception):
    """An expected problem with the input: reported without a traceback."""


# --------------------------------------------------------------------------
# Validation helpers


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_int(value):
    return isinstance(value, int) and not isinstance(value, bool)


class Doc:
    """A parsed JSON value with the file it came from, for error messages."""

    def __init__(self, path, where=""):
        self.path = path
        self.where = where

    def fail(self, key, problem):
        raise InputError("%s: key '%s' %s" % (self.path, self.where + key, problem))

    def get(self, obj, key, kind, optional=False, nullable=False):
        """obj[key] checked against kind: 'str', 'int', 'number', 'rate', 'list', 'dict'."""
        if not isinstance(obj, dict):
            raise InputError("%s: %s is not a JSON object" % (self.path, self.where.rstrip(".") or "the top level"))
        if key not in obj:
            if optional:
                return None
            self.fail(key, "is missing")
        value = obj[key]
        if value is None:
            if nullable or optional:
                return None
            self.fail(key, "is null")
        checks = {
            "str": lambda v: isinstance(v, str),
            "int": _is_int,
            "number": _is_number,
            "rate": lambda v: _is_number(v) and 0.0 <= v <= 1.0,
            "list": lambda v: isinstance(v, list),
            "dict": lambda v: isinstance(v, dict),
        }
        names = {"str": "a string", "int": "an integer", "number": "a finite number",
                 "rate": "a number in [0, 1]", "list": "a list", "dict": "an object"}
        if not checks[kind](value):
            self.fail(key, "must be %s, got %s" % (names[kind], _short(value)))
        return value

    def sub(self, where):
        return Doc(self.path, self.where + where)


def _short(value):
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError("%s: file is missing" % path)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("%s: cannot read: %s" % (path, e))
    except json.JSONDecodeError as e:
        raise InputError("%s: not valid JSON: %s" % (path, e))


# --------------------------------------------------------------------------
# Loading


class Run:
    pass


class CurriculumSet:
    pass


def load_summary(path):
    data = load_json(path)
    doc = Doc(path)
    summary = {
        "rounds": doc.get(data, "rounds", "int"),
        "train_wall_seconds": doc.get(data, "train_wall_seconds", "number"),
        "best_round": doc.get(data, "best_round", "int", optional=True),
    }
    test = doc.get(data, "test", "dict")
    t = doc.sub("test.")
    episodes = t.get(test, "episodes", "int")
    if episodes <= 0:
        t.fail("episodes", "must be positive, got %d" % episodes)
    summary["episodes"] = episodes
    for key in ("success_rate", "collision_rate", "truncation_rate", "deadlock_rate"):
        summary[key] = t.get(test, key, "rate")
    ci = t.get(test, "success_ci95", "list")
    if len(ci) != 2 or not all(_is_number(v) and 0.0 <= v <= 1.0 for v in ci) or ci[0] > ci[1]:
        t.fail("success_ci95", "must be [lo, hi] with 0 <= lo <= hi <= 1, got %s" % _short(ci))
    summary["success_ci95"] = (float(ci[0]), float(ci[1]))
    for key in ("path_length_mean", "path_ratio_mean"):
        summary[key] = t.get(test, key, "number", nullable=True)
    for key in ("path_steps_mean", "path_ratio_max", "path_steps_ratio_mean", "wall_seconds"):
        summary[key] = t.get(test, key, "number", optional=True)
    if summary["success_rate"] == 0.0:  # means over no success: whatever the writer put there means nothing
        for key in ("path_length_mean", "path_ratio_mean", "path_steps_mean", "path_ratio_max",
                    "path_steps_ratio_mean"):
            summary[key] = None
    if summary["best_round"] is not None and summary["best_round"] <= 0:  # no best-round selection
        summary["best_round"] = None
    return summary


def load_metrics(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            rows = list(reader)
    except FileNotFoundError:
        raise InputError("%s: file is missing" % path)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("%s: cannot read: %s" % (path, e))
    if not rows:
        raise InputError("%s: empty file, expected the header %s" % (path, ",".join(METRICS_COLUMNS)))
    header = [h.strip() for h in rows[0]]
    missing = [c for c in METRICS_COLUMNS if c not in header]
    if missing:
        raise InputError("%s: header lacks column '%s' (header: %s)" % (path, missing[0], ",".join(header)))
    i_round = header.index("round")
    i_succ = header.index("eval_success_rate")
    rounds, success = [], []
    for line_no, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise InputError("%s: line %d has %d fields, the header %d" % (path, line_no, len(row), len(header)))
        try:
            r = int(row[i_round])
        except ValueError:
            raise InputError("%s: line %d: column 'round' is not an integer: %r" % (path, line_no, row[i_round]))
        try:
            s = float(row[i_succ])
        except ValueError:
            s = float("nan")
        if not (0.0 <= s <= 1.0):
            raise InputError("%s: line %d: column 'eval_success_rate' is not a number in [0, 1]: %r"
                             % (path, line_no, row[i_succ]))
        rounds.append(r)
        success.append(s)
    return rounds, success


def _check_cell(value, what, doc, dims):
    if (not isinstance(value, list) or len(value) != dims
            or not all(_is_int(v) for v in value)):
        doc.fail(what, "must be a list of %d integers, got %s" % (dims, _short(value)))
    if dims == 3 and not 0 <= value[2] <= 7:
        doc.fail(what, "heading %d is not in 0..7" % value[2])
    return tuple(value)


def parse_episode(obj, doc):
    seed = doc.get(obj, "seed", "int")
    rows = doc.get(obj, "map", "list")
    if not rows or not all(isinstance(r, str) for r in rows):
        doc.fail("map", "must be a non-empty list of strings")
    width = len(rows[0])
    for y, row in enumerate(rows):
        if len(row) != width or width == 0:
            doc.fail("map", "row %d has width %d, row 0 has %d" % (y, len(row), width))
        if set(row) - {".", "@"}:
            doc.fail("map", "row %d has characters other than '.' and '@'" % y)
    corner = doc.get(obj, "corner_cutting", "str")
    if corner not in ("allow", "forbid"):
        doc.fail("corner_cutting", "must be \"allow\" or \"forbid\", got %s" % _short(corner))
    start = _check_cell(doc.get(obj, "start", "list"), "start", doc, 3)
    goal = _check_cell(doc.get(obj, "goal", "list"), "goal", doc, 2)
    for what, (x, y) in (("start", start[:2]), ("goal", goal)):
        if not (0 <= x < width and 0 <= y < len(rows)):
            doc.fail(what, "cell (%d, %d) is outside the %dx%d map" % (x, y, width, len(rows)))
    actions = doc.get(obj, "actions", "list")
    poses_raw = doc.get(obj, "poses", "list")
    if not poses_raw:
        doc.fail("poses", "is empty (it starts with the start pose)")
    poses = [_check_cell(p, "poses[%d]" % i, doc, 3) for i, p in enumerate(poses_raw)]
    outcome = doc.get(obj, "outcome", "str")
    if outcome not in OUTCOMES:
        doc.fail("outcome", "must be one of %s, got %s" % ("/".join(OUTCOMES), _short(outcome)))
    return {
        "seed": seed, "map": rows, "corner_cutting": corner, "start": start, "goal": goal,
        "n_actions": len(actions), "poses": poses, "outcome": outcome,
        "path_length": float(doc.get(obj, "path_length", "number")),
        "optimal_length": doc.get(obj, "optimal_length", "number", optional=True),
    }


def load_episodes(path):
    episodes = {}
    order = []
    duplicates = 0
    try:
        with gzip.open(path, "rt", encoding="utf-8") as f:
            for line_no, line in enumerate(f, start=1):
                if not line.strip():
                    continue
                try:
                    obj = json.loads(line)
                except json.JSONDecodeError as e:
                    raise InputError("%s: line %d is not valid JSON: %s" % (path, line_no, e))
                ep = parse_episode(obj, Doc(path, "line %d: " % line_no))
                if ep["seed"] in episodes:
                    duplicates += 1
                    continue
                episodes[ep["seed"]] = ep
                order.append(ep["seed"])
    except FileNotFoundError:
        raise InputError("%s: file is missing" % path)
    except (OSError, EOFError, UnicodeDecodeError, zlib.error) as e:
        raise InputError("%s: cannot read as gzip text: %s" % (path, e))
    return episodes, order, duplicates


def load_set(directory, warnings):
    path = os.path.join(directory, "curriculum.json")
    data = load_json(path)
    doc = Doc(path)
    cs = CurriculumSet()
    cs.dir = directory
    cs.name = doc.get(data, "name", "str")
    if not cs.name.strip():
        doc.fail("name", "is empty")
    cs.config = doc.get(data, "config", "str")
    cs.command = doc.get(data, "command", "str")
    cs.seed = doc.get(data, "seed", "int")

    algorithms = doc.get(data, "algorithms", "list")
    if not algorithms:
        doc.fail("algorithms", "is empty")
    for i, a in enumerate(algorithms):
        if not isinstance(a, str) or not a:
            doc.fail("algorithms[%d]" % i, "must be a non-empty string, got %s" % _short(a))
    if len(set(algorithms)) != len(algorithms):
        doc.fail("algorithms", "lists an algorithm twice")
    cs.algorithms = list(algorithms)

    stages = doc.get(data, "stages", "list")
    if not stages:
        doc.fail("stages", "is empty")
    cs.stages, cs.parents, cs.stage_configs = [], {}, {}
    for i, st in enumerate(stages):
        sd = doc.sub("stages[%d]." % i)
        name = sd.get(st, "name", "str")
        if not name or name in cs.parents:
            sd.fail("name", "is empty or repeats another stage: %s" % _short(name))
        parent = sd.get(st, "parent", "str", nullable=True)
        cs.stages.append(name)
        cs.parents[name] = parent
        cs.stage_configs[name] = sd.get(st, "config", "str", optional=True)
    for i, name in enumerate(cs.stages):
        parent = cs.parents[name]
        if parent is not None and parent not in cs.parents:
            doc.fail("stages[%d].parent" % i, "names an unknown stage %s" % _short(parent))

    paper = doc.get(data, "paper", "dict")
    cs.paper = {}
    for stage, per_alg in paper.items():
        if stage not in cs.parents:
            warnings.append("%s: paper lists stage '%s', which is not in stages" % (path, stage))
        if not isinstance(per_alg, dict):
            doc.fail("paper.%s" % stage, "must be an object {algorithm: {success, text}}")
        for alg, entry in per_alg.items():
            pd = doc.sub("paper.%s.%s." % (stage, alg))
            success = pd.get(entry, "success", "rate", nullable=True)
            text = pd.get(entry, "text", "str")
            cs.paper[(stage, alg)] = (success, text)

    runs = doc.get(data, "runs", "list")
    cs.runs = {}
    for i, entry in enumerate(runs):
        rd = doc.sub("runs[%d]." % i)
        alg = rd.get(entry, "algorithm", "str")
        stage = rd.get(entry, "stage", "str")
        if alg not in cs.algorithms:
            rd.fail("algorithm", "is %s, which is not in algorithms" % _short(alg))
        if stage not in cs.parents:
            rd.fail("stage", "is %s, which is not in stages" % _short(stage))
        if (alg, stage) in cs.runs:
            rd.fail("stage", "repeats the run (%s, %s)" % (alg, stage))
        run = Run()
        run.algorithm, run.stage = alg, stage
        run.rel_dir = rd.get(entry, "dir", "str")
        run.dir = os.path.join(directory, run.rel_dir)
        run.listed_wall = rd.get(entry, "train_wall_seconds", "number", optional=True)
        cs.runs[(alg, stage)] = run
    for stage in cs.stages:
        for alg in cs.algorithms:
            if (alg, stage) not in cs.runs:
                raise InputError("%s: key 'runs' has no entry for algorithm '%s', stage '%s'"
                                 % (path, alg, stage))

    total = doc.get(data, "total_wall_seconds", "dict")
    cs.total_wall = {}
    for alg in cs.algorithms:
        cs.total_wall[alg] = doc.sub("total_wall_seconds.").get(total, alg, "number")

    for (alg, stage), run in cs.runs.items():
        load_run(run, warnings)
    return cs


def wilson(p, n):
    denom = 1.0 + WILSON_Z ** 2 / n
    centre = (p + WILSON_Z ** 2 / (2 * n)) / denom
    half = WILSON_Z * math.sqrt(p * (1 - p) / n + WILSON_Z ** 2 / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def load_run(run, warnings):
    summary_path = os.path.join(run.dir, "summary.json")
    metrics_path = os.path.join(run.dir, "metrics.csv")
    dump_path = os.path.join(run.dir, "test_episodes.jsonl.gz")
    run.summary_path, run.metrics_path, run.dump_path = summary_path, metrics_path, dump_path
    run.summary = load_summary(summary_path)
    run.rounds, run.curve = load_metrics(metrics_path)
    run.episodes, run.order, duplicates = load_episodes(dump_path)

    s = run.summary
    if run.listed_wall is not None and abs(run.listed_wall - s["train_wall_seconds"]) > \
            0.01 * max(1.0, s["train_wall_seconds"]):
        warnings.append("%s: train_wall_seconds %.3g differs from curriculum.json's %.3g"
                        % (summary_path, s["train_wall_seconds"], run.listed_wall))
    if len(run.rounds) != s["rounds"]:
        warnings.append("%s: %d rows, but summary.json says rounds = %d"
                        % (metrics_path, len(run.rounds), s["rounds"]))
    if any(b <= a for a, b in zip(run.rounds, run.rounds[1:])):
        warnings.append("%s: column 'round' is not strictly increasing" % metrics_path)
    if s["best_round"] is not None and run.rounds and s["best_round"] not in run.rounds:
        warnings.append("%s: best_round %d is not a round of metrics.csv" % (summary_path, s["best_round"]))
    lo, hi = wilson(s["success_rate"], s["episodes"])
    if abs(lo - s["success_ci95"][0]) > 1e-3 or abs(hi - s["success_ci95"][1]) > 1e-3:
        warnings.append("%s: test.success_ci95 [%.4f, %.4f] is not the Wilson interval of %.4f over %d "
                        "episodes ([%.4f, %.4f])" % (summary_path, s["success_ci95"][0], s["success_ci95"][1],
                                                    s["success_rate"], s["episodes"], lo, hi))
    if duplicates:
        warnings.append("%s: %d episodes repeat an earlier seed (the first one is used)" % (dump_path, duplicates))
    n = len(run.episodes)
    if n != s["episodes"]:
        warnings.append("%s: %d episodes, but summary.json says test.episodes = %d" % (dump_path, n, s["episodes"]))
    if n:
        counts = {o: 0 for o in OUTCOMES}
        for ep in run.episodes.values():
            counts[ep["outcome"]] += 1
        for outcome, key in (("success", "success_rate"), ("collision", "collision_rate"),
                             ("truncated", "truncation_rate"), ("deadlock", "deadlock_rate")):
            if abs(counts[outcome] / n - s[key]) > 0.5 / n + 1e-9:
                warnings.append("%s: %s in %d of %d episodes (%.4f), but summary.json says test.%s = %.4f"
                                % (dump_path, outcome, counts[outcome], n, counts[outcome] / n, key, s[key]))


def check_same_tasks(cs):
    """A seed must name the same task in every run of one stage."""
    for stage in cs.stages:
        runs = [cs.runs[(alg, stage)] for alg in cs.algorithms]
        first = runs[0]
        for other in runs[1:]:
            for seed in first.order:
                b = other.episodes.get(seed)
                if b is None:
                    continue
                a = first.episodes[seed]
                if task_key(a) != task_key(b):
                    raise InputError("%s and %s: seed %d is not the same task (map, start, goal or corner rule "
                                     "differ), but runs of one stage must share their test tasks"
                                     % (first.dump_path, other.dump_path, seed))


def task_key(ep):
    return (tuple(ep["map"]), ep["start"], ep["goal"], ep["corner_cutting"])


# --------------------------------------------------------------------------
# Example selection


def obstacles_near_line(ep):
    sx, sy = ep["start"][0] + 0.5, ep["start"][1] + 0.5
    gx, gy = ep["goal"][0] + 0.5, ep["goal"][1] + 0.5
    vx, vy = gx - sx, gy - sy
    length2 = vx * vx + vy * vy
    count = 0
    for y, row in enumerate(ep["map"]):
        for x, c in enumerate(row):
            if c != "@":
                continue
            px, py = x + 0.5 - sx, y + 0.5 - sy
            t = 0.0 if length2 == 0 else max(0.0, min(1.0, (px * vx + py * vy) / length2))
            if math.hypot(px - t * vx, py - t * vy) <= NEAR_LINE + 1e-9:
                count += 1
    return count


def straight_distance(ep):
    return math.hypot(ep["goal"][0] - ep["start"][0], ep["goal"][1] - ep["start"][1])


def rank_key(ep, primary_succeeded):
    """Smaller is better."""
    return (0 if primary_succeeded else 1, -obstacles_near_line(ep), -straight_distance(ep), ep["seed"])


def primary_of(cs):
    return PRIMARY_ALGORITHM if PRIMARY_ALGORITHM in cs.algorithms else cs.algorithms[0]


def candidate_seeds(cs, stage):
    """Seeds of the primary dump that every algorithm's dump of the stage holds (all of them if none)."""
    primary = cs.runs[(primary_of(cs), stage)]
    shared = [s for s in primary.order
              if all(s in cs.runs[(alg, stage)].episodes for alg in cs.algorithms)]
    return (shared, True) if shared else (list(primary.order), False)


def choose_examples(sets, stage):
    """Returns ({set index: seed or None}, common, note)."""
    present = [i for i, cs in enumerate(sets) if stage in cs.parents]
    choice, notes = {}, []
    per_set = {}
    for i in present:
        cs = sets[i]
        primary = cs.runs[(primary_of(cs), stage)]
        seeds, shared = candidate_seeds(cs, stage)
        if not shared and seeds and len(cs.algorithms) > 1:
            notes.append("%s: no test seed is in every algorithm's dump; the other algorithms are missing "
                         "from the figure" % sets[i].label)
        per_set[i] = {s: primary.episodes[s]["outcome"] == "success" for s in seeds}

    # A task (map, start, goal, corner rule) that the primary algorithm solved in every set, matched by
    # content, so that sets whose test seeds differ can still share one.
    common_choice = None
    if len(present) > 1:
        solved = []
        for i in present:
            primary = sets[i].runs[(primary_of(sets[i]), stage)]
            by_task = {}
            for seed in sorted(s for s, won in per_set[i].items() if won):
                by_task.setdefault(task_key(primary.episodes[seed]), seed)
            solved.append(by_task)
        common = set(solved[0])
        for by_task in solved[1:]:
            common &= set(by_task)
        if common:
            ref = sets[present[0]].runs[(primary_of(sets[present[0]]), stage)]
            best = min(common, key=lambda k: rank_key(ref.episodes[solved[0][k]], True))
            common_choice = {i: solved[n][best] for n, i in enumerate(present)}
    for i in present:
        if common_choice is not None:
            choice[i] = common_choice[i]
            continue
        cs = sets[i]
        primary = cs.runs[(primary_of(cs), stage)]
        if not per_set[i]:
            choice[i] = None
            notes.append("%s: the dump of %s holds no test episode" % (cs.label, primary_of(cs)))
            continue
        best = min((primary.episodes[s] for s in per_set[i]), key=lambda ep: rank_key(ep, per_set[i][ep["seed"]]))
        choice[i] = best["seed"]
        if not per_set[i][best["seed"]]:
            notes.append("%s: %s solved no test task of this stage; the figure shows its best-ranked failure"
                         % (cs.label, display_name(primary_of(cs))))
    return choice, common_choice is not None, notes


# --------------------------------------------------------------------------
# Formatting


def display_name(alg):
    return ALGORITHM_NAMES.get(alg, alg)


def md(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def pct(x, digits=1):
    return "—" if x is None else "%.*f%%" % (digits, 100.0 * x)


def num(x, fmt="%.2f"):
    return "—" if x is None else fmt % x


def fmt_seconds(s):
    if s is None:
        return "—"
    if s < 60:
        return "%.1f s" % s
    if s < 3600:
        return "%d min %02d s" % (int(s // 60), int(round(s % 60)) % 60)
    return "%d h %02d min" % (int(s // 3600), int(round((s % 3600) / 60)) % 60)


def safe_name(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "stage"


# --------------------------------------------------------------------------
# Figures


def curve_style(alg_index, set_index):
    """(colour, line style) of a curve: the colour follows the algorithm, the style the config set.

    Both indices count in order of first appearance; scripts/report/sweep_report.py uses the same
    pairs for its seed-band curves, so an algorithm has one colour in both reports."""
    return COLORS[alg_index % len(COLORS)], LINESTYLES[set_index % len(LINESTYLES)]


def style_of(sets, i, alg):
    algs = []
    for cs in sets:
        for a in cs.algorithms:
            if a not in algs:
                algs.append(a)
    return curve_style(algs.index(alg), i)


def plot_curves(plt, sets, stage, path):
    from matplotlib.ticker import MaxNLocator
    fig, ax = plt.subplots(figsize=(7.5, 4.2), dpi=120)
    drawn = 0
    for i, cs in enumerate(sets):
        if stage not in cs.parents:
            continue
        for alg in cs.algorithms:
            run = cs.runs[(alg, stage)]
            color, ls = style_of(sets, i, alg)
            label = "%s · %s" % (cs.label, display_name(alg)) if len(sets) > 1 else display_name(alg)
            if run.rounds:
                ax.plot(run.rounds, run.curve, color=color, linestyle=ls, linewidth=1.4, label=label)
                drawn += 1
                best = run.summary["best_round"]
                if best is not None and best in run.rounds:
                    ax.plot([best], [run.curve[run.rounds.index(best)]], marker="o", color=color,
                            markersize=6, markeredgecolor="black", linestyle="none")
            else:
                ax.plot([], [], color=color, linestyle=ls, label=label + " (no rounds)")
    ref = PAPER_REFS.get(stage)
    ax.set_title("Stage %s: greedy evaluation success after each round%s"
                 % (stage, " (cf. paper %s)" % ref["curve"] if ref else ""), fontsize=10)
    ax.set_xlabel("round of parameter update (p_step)")
    ax.set_ylabel("success probability")
    ax.set_ylim(-0.02, 1.02)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(True, alpha=0.3)
    if drawn or ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def plot_paths(plt, sets, stage, choice, path):
    present = [i for i in range(len(sets)) if i in choice]
    n = len(present)
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 5.6), dpi=110, squeeze=False)
    for col, i in enumerate(present):
        ax = axes[0][col]
        cs = sets[i]
        seed = choice[i]
        if seed is None:
            ax.text(0.5, 0.5, "no test episode", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        base = cs.runs[(primary_of(cs), stage)].episodes[seed]
        rows = base["map"]
        h, w = len(rows), len(rows[0])
        grid = [[1 if c == "@" else 0 for c in row] for row in rows]
        ax.imshow(grid, origin="lower", extent=(0, w, 0, h), cmap="Greys", vmin=0, vmax=1.25,
                  interpolation="nearest", zorder=0)
        ax.set_xticks(range(0, w + 1), minor=True)
        ax.set_yticks(range(0, h + 1), minor=True)
        ax.grid(which="both", color="#cccccc", linewidth=0.4)
        ax.add_patch(plt.Rectangle((0, 0), w, h, fill=False, edgecolor="black", linewidth=1.2, clip_on=False))
        xs_all, ys_all = [0, w], [0, h]
        algs = cs.algorithms
        order = [primary_of(cs)] + [a for a in algs if a != primary_of(cs)]
        for k, alg in enumerate(order):
            ep = cs.runs[(alg, stage)].episodes.get(seed)
            color, _ = style_of(sets, i, alg)
            if ep is None:
                ax.plot([], [], color=color, label="%s: seed not in its dump" % display_name(alg))
                continue
            off = (k - (len(order) - 1) / 2.0) * 0.12
            xs = [p[0] + 0.5 + off for p in ep["poses"]]
            ys = [p[1] + 0.5 + off for p in ep["poses"]]
            xs_all += xs
            ys_all += ys
            label = "%s: %s, length %.1f" % (display_name(alg), ep["outcome"], ep["path_length"])
            ax.plot(xs, ys, color=color, linewidth=2.0 if k == 0 else 1.6,
                    linestyle="-" if k == 0 else "--", marker=".", markersize=4, label=label, zorder=3 + k)
            if ep["outcome"] != "success":
                ax.plot([xs[-1]], [ys[-1]], marker="X", color=color, markersize=10,
                        markeredgecolor="black", linestyle="none", zorder=6)
        sx, sy, sh = base["start"]
        gx, gy = base["goal"]
        ax.plot([sx + 0.5], [sy + 0.5], marker="o", color="#2ca02c", markersize=8,
                markeredgecolor="black", linestyle="none", zorder=7, label="start (arrow: heading %d°)" % (45 * sh))
        dx, dy = HEADING_DX[sh], HEADING_DY[sh]
        norm = math.hypot(dx, dy) / 1.6  # arrow 1.6 cells long, so the start marker does not hide it
        ax.annotate("", xy=(sx + 0.5 + dx / norm, sy + 0.5 + dy / norm), xytext=(sx + 0.5, sy + 0.5),
                    arrowprops=dict(arrowstyle="-|>", color="black", linewidth=1.8), zorder=8)
        ax.plot([gx + 0.5], [gy + 0.5], marker="*", color="#ffbf00", markersize=16,
                markeredgecolor="black", linestyle="none", zorder=7, label="goal")
        ax.set_xlim(min(xs_all) - 0.3 if min(xs_all) < 0 else 0, max(xs_all) + 0.3 if max(xs_all) > w else w)
        ax.set_ylim(min(ys_all) - 0.3 if min(ys_all) < 0 else 0, max(ys_all) + 0.3 if max(ys_all) > h else h)
        ax.set_aspect("equal")
        step = max(1, int(math.ceil(max(w, h) / 10.0)))
        ax.set_xticks(range(0, w + 1, step))
        ax.set_yticks(range(0, h + 1, step))
        ax.set_xlabel("x")
        ax.set_ylabel("y (up)")
        opt = base["optimal_length"]
        ax.set_title("%s — seed %d%s" % (cs.label, seed, ", optimum %.1f" % opt if opt is not None else ""),
                     fontsize=10)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=1, frameon=False)
    ref = PAPER_REFS.get(stage)
    fig.suptitle("Stage %s: example test task%s" % (stage, " (cf. paper %s)" % ref["paths"] if ref else ""),
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(path, format="png", bbox_inches="tight", pad_inches=0.15)
    plt.close(fig)


# --------------------------------------------------------------------------
# Report


def stage_order(sets):
    order = []
    for cs in sets:
        for st in cs.stages:
            if st not in order:
                order.append(st)
    return order


def stage_table(sets, stage):
    has_steps_ratio = any(cs.runs[(a, stage)].summary["path_steps_ratio_mean"] is not None
                          for cs in sets if stage in cs.parents for a in cs.algorithms)
    head = ["config set", "algorithm", "success [95% Wilson]", "collision", "truncation", "deadlock",
            "path length (Euclid.; steps)", "path ratio to optimum (max)"]
    if has_steps_ratio:
        head.append("steps ratio")
    head += ["planning / query", "training wall", "paper", "ours − paper"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for cs in sets:
        if stage not in cs.parents:
            continue
        for alg in cs.algorithms:
            s = cs.runs[(alg, stage)].summary
            lo, hi = s["success_ci95"]
            length = num(s["path_length_mean"])
            if s["path_steps_mean"] is not None and s["path_length_mean"] is not None:
                length += "; %.1f" % s["path_steps_mean"]
            ratio = num(s["path_ratio_mean"], "%.3f")
            if s["path_ratio_max"] is not None and s["path_ratio_mean"] is not None:
                ratio += " (%.2f)" % s["path_ratio_max"]
            per_query = None
            if s["wall_seconds"] is not None:
                per_query = "%.3g ms" % (1000.0 * s["wall_seconds"] / s["episodes"])
            paper_success, paper_text = cs.paper.get((stage, alg), (None, None))
            delta = "—"
            if paper_success is not None:
                delta = "%+.1f pp" % (100.0 * (s["success_rate"] - paper_success))
            row = [md(cs.label), md(display_name(alg)),
                   "**%s** [%.1f, %.1f] (n = %d)" % (pct(s["success_rate"]), 100 * lo, 100 * hi, s["episodes"]),
                   pct(s["collision_rate"]), pct(s["truncation_rate"]), pct(s["deadlock_rate"]),
                   length, ratio]
            if has_steps_ratio:
                row.append(num(s["path_steps_ratio_mean"], "%.3f"))
            row += [per_query or "—", fmt_seconds(s["train_wall_seconds"]),
                    md(paper_text) if paper_text is not None else "—", delta]
            lines.append("| " + " | ".join(row) + " |")
    return lines


def example_caption(sets, stage, choice, common):
    def outcomes(cs, seed):
        return ", ".join("%s %s" % (display_name(a), cs.runs[(a, stage)].episodes[seed]["outcome"]
                                    if seed in cs.runs[(a, stage)].episodes else "not in its dump")
                         for a in cs.algorithms)

    def task(ep):
        near = obstacles_near_line(ep)
        return "%d obstacle cell%s within %g cell of the straight start–goal line, corner cutting `%s`" % (
            near, "" if near == 1 else "s", NEAR_LINE, ep["corner_cutting"])

    shown = [(i, seed) for i, seed in sorted(choice.items()) if seed is not None]
    if not shown:
        return "No example: no run of this stage dumped a test episode."
    rule = ("Chosen deterministically: a task %s solved, with the most obstacle cells near the start–goal line, "
            "then the longest line, then the smallest seed; every algorithm is drawn on that same task whatever "
            "its outcome (✕ marks where a failed path ends). y points up; the arrow is the start heading."
            % display_name(primary_of(sets[shown[0][0]])))
    if common and len(shown) > 1:
        i0, seed = shown[0]
        base = sets[i0].runs[(primary_of(sets[i0]), stage)].episodes[seed]
        if all(sd == seed for _, sd in shown):
            which = "seed %d in every config set, the same task" % seed
        else:
            which = "the same task in every config set (%s)" % ", ".join(
                "`%s` seed %d" % (md(sets[i].label), sd) for i, sd in shown)
        return "Example test task: %s (%s). Outcomes: %s. %s" % (
            which, task(base), "; ".join("`%s`: %s" % (md(sets[i].label), outcomes(sets[i], sd)) for i, sd in shown),
            rule)
    parts = []
    for i, seed in shown:
        cs = sets[i]
        base = cs.runs[(primary_of(cs), stage)].episodes[seed]
        parts.append("`%s`: seed %d (%s; outcomes: %s)" % (md(cs.label), seed, task(base), outcomes(cs, seed)))
    extra = ""
    if len(shown) > 1:
        extra = " Each config set has its own task: no task that %s solved in every set is in all of them." % (
            display_name(primary_of(sets[shown[0][0]])))
    return "Example test task%s: %s.%s %s" % ("s" if len(shown) > 1 else "", "; ".join(parts), extra, rule)


def build_report(sets, stages, figures, examples, warnings, argv_cmd, out_dir):
    rel = lambda p: os.path.relpath(p, out_dir).replace(os.sep, "/")
    L = []
    title_sets = " vs ".join("`%s`" % cs.label for cs in sets)
    L.append("# Reproduction report: curriculum %s" % title_sets)
    L.append("")
    L.append("Generated by `scripts/report/make_report.py` from %d curriculum run%s. Every number below is read "
             "from the run directories listed; the paper's numbers come from each run's `curriculum.json` "
             "(see `docs/paper-mapping.md` §12 for their source)." % (len(sets), "s" if len(sets) > 1 else ""))
    L.append("")
    L.append("## What was run")
    L.append("")
    for cs in sets:
        L.append("- **%s**: config `%s`, seed %d, output directory `%s`" % (md(cs.label), cs.config, cs.seed,
                                                                       os.path.normpath(cs.dir)))
        L.append("  - command: `%s`" % cs.command)
        chain = ", ".join("%s ← %s" % (st, cs.parents[st]) if cs.parents[st] else "%s (from scratch)" % st
                          for st in cs.stages)
        L.append("  - stages (← initialised from): %s" % chain)
        for st in cs.stages:
            if cs.stage_configs.get(st):
                L.append("    - `%s`: `%s`" % (st, cs.stage_configs[st]))
        L.append("  - algorithms: %s" % ", ".join("`%s` (%s)" % (a, display_name(a)) for a in cs.algorithms))
    L.append("")
    all_algs = []
    for cs in sets:
        for a in cs.algorithms:
            if a not in all_algs:
                all_algs.append(a)
    L.append("Total curriculum wall time per algorithm (`total_wall_seconds` of curriculum.json, all stages):")
    L.append("")
    L.append("| config set | " + " | ".join(md(display_name(a)) for a in all_algs) + " |")
    L.append("|---|" + "---|" * len(all_algs))
    for cs in sets:
        L.append("| %s | " % md(cs.label) + " | ".join(fmt_seconds(cs.total_wall.get(a)) for a in all_algs) + " |")
    L.append("")

    L.append("## Headline: test success per stage")
    L.append("")
    cols = [(cs, a) for cs in sets for a in cs.algorithms]
    L.append("| stage | " + " | ".join("%s · %s" % (md(cs.label), md(display_name(a))) for cs, a in cols)
             + " | paper (" + ", ".join(md(display_name(a)) for a in all_algs) + ") |")
    L.append("|---|" + "---|" * (len(cols) + 1))
    for stage in stages:
        cells = []
        for cs, a in cols:
            if stage in cs.parents:
                cells.append(pct(cs.runs[(a, stage)].summary["success_rate"]))
            else:
                cells.append("not run")
        paper_cells = []
        for a in all_algs:
            text = next((cs.paper[(stage, a)][1] for cs in sets if (stage, a) in cs.paper), None)
            paper_cells.append(md(text) if text else "—")
        L.append("| %s | %s | %s |" % (md(stage), " | ".join(cells), "; ".join(paper_cells)))
    L.append("")
    L.append("Success = the greedy policy reaches the goal cell; test tasks are the `test_episodes.jsonl.gz` dumps "
             "(n per run in the stage tables). Path lengths and ratios are means over successful episodes; "
             "the ratio is against the motion-model optimum (Dijkstra over (x, y, h), docs/paper-mapping.md §13).")
    L.append("")

    for stage in stages:
        ref = PAPER_REFS.get(stage)
        parents = sorted({cs.parents[stage] or "" for cs in sets if stage in cs.parents})
        parent_txt = ", ".join("`%s`" % p for p in parents if p)
        L.append("## Stage `%s`%s" % (stage, " (initialised from %s)" % parent_txt if parent_txt else ""))
        L.append("")
        if ref:
            L.append("Paper counterpart: %s (parameters), %s (curve), %s (paths)." % (ref["table"], ref["curve"],
                                                                                    ref["paths"]))
            L.append("")
        missing = [cs.label for cs in sets if stage not in cs.parents]
        if missing:
            L.append("Not run by: %s." % ", ".join("`%s`" % m for m in missing))
            L.append("")
        L.extend(stage_table(sets, stage))
        L.append("")
        curve, paths = figures[stage]
        L.append("![Stage %s: evaluation success per round](%s)" % (stage, rel(curve)))
        L.append("")
        L.append("*Greedy evaluation success probability after each round of parameter update%s. "
                 "A dot marks the round whose weights were tested (`best_round`).*"
                 % (" (counterpart of the paper's %s)" % ref["curve"] if ref else ""))
        L.append("")
        L.append("![Stage %s: example paths](%s)" % (stage, rel(paths)))
        L.append("")
        choice, common, notes = examples[stage]
        L.append("*" + example_caption(sets, stage, choice, common) + "*")
        for note in notes:
            L.append("")
            L.append("Note: %s." % md(note))
        L.append("")

    L.append("## Consistency checks")
    L.append("")
    L.append("The script cross-checks each run's `summary.json` against its `metrics.csv` and its episode dump "
             "(episode count, outcome rates, Wilson interval, round count) and checks that a seed names the same "
             "task in every run of a stage.")
    L.append("")
    if warnings:
        for w in warnings:
            L.append("- %s" % md(w))
    else:
        L.append("All checks passed.")
    L.append("")

    L.append("## How to reproduce")
    L.append("")
    L.append("From the repository root, after building (`scripts/build.sh`):")
    L.append("")
    for cs in sets:
        L.append("    %s" % cs.command)
    L.append("    %s" % argv_cmd)
    L.append("")
    L.append("Every test episode is dumped (map, start, goal, actions, poses, outcome); the independent checker "
             "replays the dumps:")
    L.append("")
    for cs in sets:
        for stage in cs.stages:
            for alg in cs.algorithms:
                L.append("    python3 scripts/verify_episodes.py %s" % shlex.quote(cs.runs[(alg, stage)].dump_path))
    L.append("")
    return "\n".join(L)


def assign_labels(sets):
    counts = {}
    for cs in sets:
        counts[cs.name] = counts.get(cs.name, 0) + 1
    seen = {}
    for cs in sets:
        if counts[cs.name] > 1:
            seen[cs.name] = seen.get(cs.name, 0) + 1
            cs.label = "%s #%d" % (cs.name, seen[cs.name])
        else:
            cs.label = cs.name


def commit_report(tmp, out_dir, text, staged):
    """Moves the staged figures [(tmp path, final path)] into place, then
    report.md (written into `tmp` first): the report appears last, once every
    figure it names is there. Raises OSError."""
    tmp_report = os.path.join(tmp, "report.md")
    with open(tmp_report, "w", encoding="utf-8") as f:
        f.write(text)
    for src, dst in staged:
        os.replace(src, dst)
    os.replace(tmp_report, os.path.join(out_dir, "report.md"))


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="make_report.py",
        description="Markdown reproduction report (report.md + figures/*.png) from qplan curriculum directories.")
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="curriculum output directory (has curriculum.json)")
    parser.add_argument("--out", metavar="REPORT_DIR", help="output directory (default: the first DIR)")
    args = parser.parse_args(argv)
    out_dir = args.out or args.dirs[0]

    warnings = []
    try:
        sets = []
        for d in args.dirs:
            if not os.path.isdir(d):
                raise InputError("%s: not a directory (expected a curriculum output with curriculum.json)" % d)
            sets.append(load_set(d, warnings))
        for cs in sets:
            check_same_tasks(cs)
    except InputError as e:
        print("make_report: error: %s" % e, file=sys.stderr)
        return 2
    assign_labels(sets)
    stages = stage_order(sets)
    examples = {stage: choose_examples(sets, stage) for stage in stages}
    for w in warnings:
        print("make_report: warning: %s" % w, file=sys.stderr)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figures_dir = os.path.join(out_dir, "figures")
    try:
        os.makedirs(figures_dir, exist_ok=True)
    except OSError as e:
        print("make_report: error: %s: cannot create: %s" % (figures_dir, e), file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp(prefix=".make_report-", dir=out_dir)
    try:
        figures, used = {}, set()
        staged = []  # (temporary file, final file)
        for stage in stages:
            base = safe_name(stage)
            name, k = base, 2
            while name in used:
                name, k = "%s_%d" % (base, k), k + 1
            used.add(name)
            final_curve = os.path.join(figures_dir, "curve_%s.png" % name)
            final_paths = os.path.join(figures_dir, "paths_%s.png" % name)
            tmp_curve = os.path.join(tmp, "curve_%s.png" % name)
            tmp_paths = os.path.join(tmp, "paths_%s.png" % name)
            plot_curves(plt, sets, stage, tmp_curve)
            plot_paths(plt, sets, stage, examples[stage][0], tmp_paths)
            staged += [(tmp_curve, final_curve), (tmp_paths, final_paths)]
            figures[stage] = (final_curve, final_paths)
        argv_cmd = " ".join(["/usr/bin/python3", "scripts/report/make_report.py"]
                            + [shlex.quote(d) for d in args.dirs]
                            + (["--out", shlex.quote(args.out)] if args.out else []))
        text = build_report(sets, stages, figures, examples, warnings, argv_cmd, out_dir)
        commit_report(tmp, out_dir, text, staged)
    except OSError as e:
        print("make_report: error: writing the report in %s: %s" % (out_dir, e), file=sys.stderr)
        return 2
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("make_report: wrote %s (%d figures)" % (os.path.join(out_dir, "report.md"), 2 * len(stages)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
