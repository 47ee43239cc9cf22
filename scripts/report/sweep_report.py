#!/usr/bin/python3
"""Report over the seeds of a `qplan sweep`: merged table and learning curves with seed bands.

Usage
-----
    /usr/bin/python3 scripts/report/sweep_report.py DIR

`qplan merge DIR` runs it (installed as <data folder>/report/sweep_report.py) once it has written
DIR/merged/table.json.  It writes

    DIR/merged/report.md                the report: what was swept, one table per stage (or task
                                        set) with mean, standard deviation, 95% interval and the
                                        per-seed values, the paper's numbers where given, and a
                                        note naming the missing or failed jobs of a partial merge;
                                        every path in it is relative
    DIR/merged/figures/curve_<stage>.png
                                        per (config, variant, algorithm) the mean over seeds of
                                        metrics.csv's eval_success_rate against round, with a
                                        min-max band over seeds (rounds that every seed has only)

Everything is written to temporary files first and renamed into place at the end, so a failed run
never leaves a half-written report.  Exit status 0 on success, 2 (with a message naming the file and
the key or line) on missing or malformed input.  Only the standard library and matplotlib (Agg).

Loaders and formatting come from make_report.py (the single-run curriculum report, `qplan report`),
which lies in the same folder both in the source tree and where it is installed.

Input
-----
DIR/sweep.json
    name, sweep_file, command ("curriculum", "train" or "bench"),
    jobs [{id, command, config, config_label, variant, algorithm, seed (int or null), ...}]
DIR/merged/table.json
    command (the same as sweep.json's),
    rows [{config, variant, algorithm, stage, n, seeds [n], jobs [n], dirs [n] (optional: bench
          rows have none; otherwise relative to DIR, each with metrics.csv and summary.json),
          success {values [n rates], mean, sd, ci95 [lo, hi]},
          path_ratio {values [n numbers or null], mean, sd, ci95} (optional)}],
    paper {stage: {algorithm: {success (rate or null), text}}} (optional),
    missing [job ids], failed [job ids]
    sd and ci95 may be null (one seed); a path_ratio mean may be null (no success in any seed).
For curriculum sweeps "stage" is the curriculum stage and "algorithm" the policy; for train sweeps
"stage" is the config's file stem and "algorithm" the policy plugin; for bench sweeps "stage" is the
task set and "algorithm" the planner.

Cross-checks (warnings, listed in the report): each row's mean and sd against its values, and each
seed's value against the success_rate / path_ratio_mean of the summary.json in its folder.

Tests: /usr/bin/python3 -m unittest discover -s tests/report   (from the repo root)
"""

import argparse
import math
import os
import shutil
import sys
import tempfile

# make_report.py lies beside this script; no __pycache__ in the (installed) data folder.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_report as mr  # noqa: E402  (the folder must be on the path first)
from make_report import Doc, InputError  # noqa: E402

COMMANDS = ("curriculum", "train", "bench")
# What "stage" and "algorithm" of a row mean, per base command.
AXIS_NAMES = {
    "curriculum": ("stage", "algorithm"),
    "train": ("config file", "policy"),
    "bench": ("task set", "planner"),
}
BAND_ALPHA = 0.18
CHECK_TOLERANCE = 1e-6


class Row:
    pass


class Sweep:
    pass


# --------------------------------------------------------------------------
# Loading


def _seed_label(seed):
    return "seed %d" % seed if seed is not None else "seed —"


def load_sweep(directory):
    path = os.path.join(directory, "sweep.json")
    data = mr.load_json(path)
    doc = Doc(path)
    sw = Sweep()
    sw.dir = directory
    sw.name = doc.get(data, "name", "str")
    sw.sweep_file = doc.get(data, "sweep_file", "str")
    sw.command = doc.get(data, "command", "str")
    if sw.command not in COMMANDS:
        doc.fail("command", "must be one of %s, got %s" % ("/".join(COMMANDS), mr._short(sw.command)))
    jobs = doc.get(data, "jobs", "list")
    if not jobs:
        doc.fail("jobs", "is empty")
    sw.jobs = {}
    sw.job_order = []
    for i, job in enumerate(jobs):
        jd = doc.sub("jobs[%d]." % i)
        entry = {
            "id": jd.get(job, "id", "str"),
            "config": jd.get(job, "config", "str"),
            "config_label": jd.get(job, "config_label", "str"),
            "variant": jd.get(job, "variant", "str"),
            "algorithm": jd.get(job, "algorithm", "str"),
            "seed": jd.get(job, "seed", "int", nullable=True),
        }
        if not entry["id"]:
            jd.fail("id", "is empty")
        if entry["id"] in sw.jobs:
            jd.fail("id", "repeats job %s" % mr._short(entry["id"]))
        sw.jobs[entry["id"]] = entry
        sw.job_order.append(entry["id"])
    return sw


def _stat(doc, obj, key, row_n, kind, optional=False):
    """A {values, mean, sd, ci95} object; kind 'rate' (success) or 'number' (path ratio, values nullable)."""
    block = doc.get(obj, key, "dict", optional=optional)
    if block is None:
        return None
    d = doc.sub(key + ".")
    values = d.get(block, "values", "list")
    if len(values) != row_n:
        d.fail("values", "has %d entries, but n = %d" % (len(values), row_n))
    for k, v in enumerate(values):
        if v is None and kind == "number":
            continue
        ok = mr._is_number(v) and (kind != "rate" or 0.0 <= v <= 1.0)
        if not ok:
            d.fail("values[%d]" % k, "must be %s, got %s"
                   % ("a number in [0, 1]" if kind == "rate" else "a finite number or null", mr._short(v)))
    present = [v for v in values if v is not None]
    stat = {"values": values,
            "mean": d.get(block, "mean", "number", nullable=bool(kind == "number" and not present)),
            "sd": d.get(block, "sd", "number", nullable=True),
            "ci95": d.get(block, "ci95", "list", nullable=True)}
    if stat["sd"] is not None and stat["sd"] < 0:
        d.fail("sd", "is negative: %s" % mr._short(stat["sd"]))
    ci = stat["ci95"]
    if ci is not None:
        if len(ci) != 2 or not all(mr._is_number(v) for v in ci) or ci[0] > ci[1]:
            d.fail("ci95", "must be [lo, hi] with lo <= hi, or null, got %s" % mr._short(ci))
        stat["ci95"] = (float(ci[0]), float(ci[1]))
    return stat


def load_table(sw, warnings):
    path = os.path.join(sw.dir, "merged", "table.json")
    data = mr.load_json(path)
    doc = Doc(path)
    command = doc.get(data, "command", "str")
    if command != sw.command:
        doc.fail("command", "is %s, but %s says %s" % (mr._short(command), os.path.join(sw.dir, "sweep.json"),
                                                       mr._short(sw.command)))
    rows = doc.get(data, "rows", "list")
    sw.rows = []
    for i, entry in enumerate(rows):
        rd = doc.sub("rows[%d]." % i)
        row = Row()
        row.index = i
        row.config = rd.get(entry, "config", "str")
        row.variant = rd.get(entry, "variant", "str")
        row.algorithm = rd.get(entry, "algorithm", "str")
        row.stage = rd.get(entry, "stage", "str")
        row.n = rd.get(entry, "n", "int")
        if row.n < 1:
            rd.fail("n", "must be at least 1, got %d" % row.n)
        row.seeds = rd.get(entry, "seeds", "list")
        row.jobs = rd.get(entry, "jobs", "list")
        for key, items in (("seeds", row.seeds), ("jobs", row.jobs)):
            if len(items) != row.n:
                rd.fail(key, "has %d entries, but n = %d" % (len(items), row.n))
        for k, seed in enumerate(row.seeds):
            if seed is not None and not mr._is_int(seed):
                rd.fail("seeds[%d]" % k, "must be an integer or null, got %s" % mr._short(seed))
        for k, job in enumerate(row.jobs):
            if not isinstance(job, str) or job not in sw.jobs:
                rd.fail("jobs[%d]" % k, "is %s, which is not a job of %s"
                        % (mr._short(job), os.path.join(sw.dir, "sweep.json")))
        row.dirs = rd.get(entry, "dirs", "list", optional=True)
        if row.dirs is not None:
            if len(row.dirs) != row.n:
                rd.fail("dirs", "has %d entries, but n = %d" % (len(row.dirs), row.n))
            for k, d in enumerate(row.dirs):
                if not isinstance(d, str) or not d:
                    rd.fail("dirs[%d]" % k, "must be a non-empty string, got %s" % mr._short(d))
                if os.path.isabs(d):
                    rd.fail("dirs[%d]" % k, "must be relative to the sweep folder, got %s" % mr._short(d))
        row.success = _stat(rd, entry, "success", row.n, "rate")
        row.path_ratio = _stat(rd, entry, "path_ratio", row.n, "number", optional=True)
        check_stat(path, "rows[%d].success" % i, row.success, warnings)
        if row.path_ratio is not None:
            check_stat(path, "rows[%d].path_ratio" % i, row.path_ratio, warnings)
        sw.rows.append(row)
    if not sw.rows:
        doc.fail("rows", "is empty")
    seen = {}
    for row in sw.rows:
        key = (row.config, row.variant, row.algorithm, row.stage)
        if key in seen:
            raise InputError("%s: key 'rows[%d]' repeats rows[%d] (config %s, variant %s, algorithm %s, stage %s)"
                             % (path, row.index, seen[key], row.config, row.variant, row.algorithm, row.stage))
        seen[key] = row.index

    sw.paper = {}
    paper = doc.get(data, "paper", "dict", optional=True) or {}
    for stage, per_alg in paper.items():
        if not isinstance(per_alg, dict):
            doc.fail("paper.%s" % stage, "must be an object {algorithm: {success, text}}")
        for alg, item in per_alg.items():
            pd = doc.sub("paper.%s.%s." % (stage, alg))
            sw.paper[(stage, alg)] = (pd.get(item, "success", "rate", nullable=True), pd.get(item, "text", "str"))

    for key in ("missing", "failed"):
        ids = doc.get(data, key, "list")
        for k, job in enumerate(ids):
            if not isinstance(job, str):
                doc.fail("%s[%d]" % (key, k), "must be a job id, got %s" % mr._short(job))
            if job not in sw.jobs:
                warnings.append("%s: %s[%d] names %s, which is not a job of sweep.json" % (path, key, k, job))
        setattr(sw, key, list(ids))
    for row in sw.rows:
        for k, job in enumerate(row.jobs):
            for key in ("missing", "failed"):
                if job in getattr(sw, key):
                    warnings.append("%s: rows[%d].jobs[%d] is %s, which '%s' lists" % (path, row.index, k, job, key))


def check_stat(path, where, stat, warnings):
    present = [v for v in stat["values"] if v is not None]
    if not present:
        return
    mean = sum(present) / len(present)
    if stat["mean"] is not None and abs(stat["mean"] - mean) > CHECK_TOLERANCE:
        warnings.append("%s: %s.mean is %.6g, but the mean of its values is %.6g" % (path, where, stat["mean"], mean))
    if len(present) > 1 and stat["sd"] is not None:
        sd = math.sqrt(sum((v - mean) ** 2 for v in present) / (len(present) - 1))
        if abs(stat["sd"] - sd) > CHECK_TOLERANCE:
            warnings.append("%s: %s.sd is %.6g, but the sample standard deviation of its values is %.6g"
                            % (path, where, stat["sd"], sd))


def load_curves(sw, warnings):
    """Per row with dirs: each seed's (rounds, success) from metrics.csv, checked against summary.json."""
    for row in sw.rows:
        row.curves = None
        if row.dirs is None:
            continue
        row.curves = []
        for k, rel in enumerate(row.dirs):
            run_dir = os.path.join(sw.dir, rel)
            if not os.path.isdir(run_dir):
                raise InputError("%s: key 'rows[%d].dirs[%d]' names %s, which is not a directory"
                                 % (os.path.join(sw.dir, "merged", "table.json"), row.index, k, run_dir))
            metrics_path = os.path.join(run_dir, "metrics.csv")
            rounds, success = mr.load_metrics(metrics_path)
            if any(b <= a for a, b in zip(rounds, rounds[1:])):
                warnings.append("%s: column 'round' is not strictly increasing (the first row of a round is used)"
                                % metrics_path)
            curve = {}
            for r, s in zip(rounds, success):
                curve.setdefault(r, s)
            row.curves.append(curve)
            summary_path = os.path.join(run_dir, "summary.json")
            summary = mr.load_summary(summary_path)
            value = row.success["values"][k]
            if abs(summary["success_rate"] - value) > CHECK_TOLERANCE:
                warnings.append("%s: test.success_rate is %.4f, but table.json rows[%d].success.values[%d] is %.4f"
                                % (summary_path, summary["success_rate"], row.index, k, value))
            if row.path_ratio is not None:
                ratio = row.path_ratio["values"][k]
                mine = summary["path_ratio_mean"]
                if (ratio is None) != (mine is None) or (ratio is not None and abs(ratio - mine) > CHECK_TOLERANCE):
                    warnings.append("%s: test.path_ratio_mean is %s, but table.json rows[%d].path_ratio.values[%d] "
                                    "is %s" % (summary_path, mr.num(mine, "%.4f"), row.index, k,
                                               mr.num(ratio, "%.4f")))


def seed_band(curves):
    """(rounds common to every seed, mean, min, max) per round."""
    if not curves:
        return [], [], [], []
    common = set(curves[0])
    for c in curves[1:]:
        common &= set(c)
    rounds = sorted(common)
    means = [sum(c[r] for c in curves) / len(curves) for r in rounds]
    lows = [min(c[r] for c in curves) for r in rounds]
    highs = [max(c[r] for c in curves) for r in rounds]
    return rounds, means, lows, highs


# --------------------------------------------------------------------------
# Formatting


def display_path(path):
    """A path as the report shows it: never absolute, so the folder can be committed.

    An absolute config or sweep file path is shown from its last `configs/` folder (where qplan keeps
    them), or by its file name when it has none."""
    if not os.path.isabs(path):
        return path.replace(os.sep, "/")
    parts = os.path.normpath(path).split(os.sep)
    if "configs" in parts:
        k = len(parts) - 1 - parts[::-1].index("configs")
        return "/".join(parts[k:])
    return parts[-1]


def pp(x):
    return "—" if x is None else "%.1f pp" % (100.0 * x)


def interval_pct(ci):
    return "—" if ci is None else "[%.1f, %.1f]%%" % (100.0 * ci[0], 100.0 * ci[1])


def mean_sd(stat, as_pct):
    if stat is None or stat["mean"] is None:
        return "—"
    if as_pct:
        text = "**%s**" % mr.pct(stat["mean"])
        return text + (" ± %s" % pp(stat["sd"]) if stat["sd"] is not None else "")
    text = "%.3f" % stat["mean"]
    if stat["sd"] is not None:
        text += " ± %.3f" % stat["sd"]
    present = sum(v is not None for v in stat["values"])
    if present < len(stat["values"]):
        text += " (%d of %d seeds)" % (present, len(stat["values"]))
    return text


def group_key(row):
    return (row.config, row.variant)


def distinct(items):
    out = []
    for x in items:
        if x not in out:
            out.append(x)
    return out


def row_label(sw, row):
    parts = []
    if len(distinct(r.config for r in sw.rows)) > 1:
        parts.append(row.config)
    if len(distinct(r.variant for r in sw.rows)) > 1:
        parts.append(row.variant)
    parts.append(mr.display_name(row.algorithm))
    return " · ".join(parts)


def stage_order(sw):
    return distinct(r.stage for r in sw.rows)


# --------------------------------------------------------------------------
# Figures


def plot_stage(plt, sw, stage, path):
    from matplotlib.ticker import MaxNLocator
    algs = distinct(r.algorithm for r in sw.rows)
    groups = distinct(group_key(r) for r in sw.rows)
    fig, ax = plt.subplots(figsize=(7.5, 4.2), dpi=120)
    for row in sw.rows:
        if row.stage != stage or row.curves is None:
            continue
        color, ls = mr.curve_style(algs.index(row.algorithm), groups.index(group_key(row)))
        label = "%s (n = %d)" % (row_label(sw, row), row.n)
        rounds, means, lows, highs = seed_band(row.curves)
        if not rounds:
            ax.plot([], [], color=color, linestyle=ls, label=label + ": no round common to all seeds")
            continue
        ax.fill_between(rounds, lows, highs, color=color, alpha=BAND_ALPHA, linewidth=0)
        ax.plot(rounds, means, color=color, linestyle=ls, linewidth=1.4, label=label)
    ref = mr.PAPER_REFS.get(stage) if sw.command == "curriculum" else None
    ax.set_title("%s %s: mean greedy evaluation success over seeds, band min–max%s"
                 % (AXIS_NAMES[sw.command][0].capitalize(), stage,
                    " (cf. paper %s)" % ref["curve"] if ref else ""), fontsize=10)
    ax.set_xlabel("round of parameter update (p_step)")
    ax.set_ylabel("success probability")
    ax.set_ylim(-0.02, 1.02)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def curve_caption(sw, stage):
    parts = []
    for row in sw.rows:
        if row.stage != stage or row.curves is None:
            continue
        rounds = seed_band(row.curves)[0]
        lengths = ", ".join("%d" % len(c) for c in row.curves)
        if rounds:
            if len(rounds) > 1:
                drawn = "rounds %d–%d drawn" % (rounds[0], rounds[-1])
            else:
                drawn = "round %d drawn" % rounds[0]
            if len(rounds) != max(len(c) for c in row.curves):
                drawn += " (%d common to all seeds)" % len(rounds)
        else:
            drawn = "no round common to all seeds, nothing drawn"
        parts.append("%s: %d seed%s with %s rounds, %s" % (mr.md(row_label(sw, row)), row.n,
                                                          "" if row.n == 1 else "s", lengths, drawn))
    return ("Mean over seeds of the greedy evaluation success after each round (`eval_success_rate` of each "
            "seed's metrics.csv); the shaded band spans the minimum to the maximum over seeds. Only rounds that "
            "every seed's metrics.csv has are drawn. " + "; ".join(parts) + ".")


# --------------------------------------------------------------------------
# Report


def stage_table(sw, stage):
    axis_alg = AXIS_NAMES[sw.command][1]
    has_ratio = any(r.path_ratio is not None for r in sw.rows if r.stage == stage)
    has_paper = any((stage, r.algorithm) in sw.paper for r in sw.rows if r.stage == stage)
    head = ["config", "variant", axis_alg, "n", "success mean ± sd", "95% interval", "per-seed success"]
    if has_ratio:
        head.append("path ratio mean ± sd")
    if has_paper:
        head += ["paper", "mean − paper"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in sw.rows:
        if row.stage != stage:
            continue
        per_seed = ", ".join("%s: %s" % (_seed_label(s), mr.pct(v)) for s, v in zip(row.seeds, row.success["values"]))
        cells = [mr.md(row.config), mr.md(row.variant), mr.md(mr.display_name(row.algorithm)), "%d" % row.n,
                 mean_sd(row.success, True), interval_pct(row.success["ci95"]), mr.md(per_seed)]
        if has_ratio:
            cells.append(mean_sd(row.path_ratio, False))
        if has_paper:
            success, text = sw.paper.get((stage, row.algorithm), (None, None))
            cells.append(mr.md(text) if text is not None else "—")
            cells.append("%+.1f pp" % (100.0 * (row.success["mean"] - success)) if success is not None else "—")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def build_report(sw, stages, figures, warnings, out_dir):
    rel = lambda p: os.path.relpath(p, out_dir).replace(os.sep, "/")
    axis_stage, axis_alg = AXIS_NAMES[sw.command]
    L = []
    L.append("# Sweep report: `%s`" % mr.md(sw.name))
    L.append("")
    L.append("Generated by `scripts/report/sweep_report.py` (run by `qplan merge`) from the sweep folder's "
             "`sweep.json`, `merged/table.json` and, for the curves, each job's `metrics.csv`. Means, standard "
             "deviations and 95% intervals are over seeds, as `qplan merge` computed them in `merged/table.json`.")
    L.append("")
    L.append("## What was swept")
    L.append("")
    seeds = sorted({s for r in sw.rows for s in r.seeds if s is not None})
    job_seeds = sorted({j["seed"] for j in sw.jobs.values() if j["seed"] is not None})
    L.append("- sweep `%s`, file `%s`" % (mr.md(sw.name), mr.md(display_path(sw.sweep_file))))
    L.append("- base command: `qplan %s`" % sw.command)
    gone = set(sw.missing) | set(sw.failed)
    L.append("- jobs: %d (%d merged, %d missing, %d failed)"
             % (len(sw.jobs), sum(j not in gone for j in sw.jobs), len(sw.missing), len(sw.failed)))
    L.append("- seeds: %s%s" % (", ".join("%d" % s for s in seeds) or "—",
                                "" if job_seeds else " (the jobs set none: each config's own seed)"))
    configs = distinct((j["config_label"], display_path(j["config"])) for j in (sw.jobs[i] for i in sw.job_order))
    L.append("- configs: %s" % ", ".join("`%s` (`%s`)" % (mr.md(a), mr.md(b)) for a, b in configs))
    variants = [v for v in distinct(r.variant for r in sw.rows) if v]
    L.append("- variants: %s" % (", ".join("`%s`" % mr.md(v) for v in variants) if variants
                                 else "none (every job runs its config as written)"))
    L.append("- %ss: %s" % (axis_alg, ", ".join("`%s` (%s)" % (mr.md(a), mr.md(mr.display_name(a)))
                                                for a in distinct(r.algorithm for r in sw.rows))))
    L.append("- %ss: %s" % (axis_stage, ", ".join("`%s`" % mr.md(s) for s in stages)))
    L.append("")
    if sw.missing or sw.failed:
        L.append("**Partial merge.** Not every job of the sweep is in the tables below: their rows have fewer "
                 "seeds (see n).")
        L.append("")
        for key, ids in (("missing", sw.missing), ("failed", sw.failed)):
            if ids:
                L.append("- %s (%d): %s" % (key, len(ids), ", ".join("`%s`" % mr.md(i) for i in ids)))
        L.append("")

    L.append("## Headline: success over seeds, mean ± sd (n)")
    L.append("")
    cols = distinct((r.config, r.variant, r.algorithm) for r in sw.rows)
    by_key = {(r.config, r.variant, r.algorithm, r.stage): r for r in sw.rows}
    labels = []
    for c, v, a in cols:
        probe = next(r for r in sw.rows if (r.config, r.variant, r.algorithm) == (c, v, a))
        labels.append(mr.md(row_label(sw, probe)))
    L.append("| %s | %s |" % (axis_stage, " | ".join(labels)))
    L.append("|---|" + "---|" * len(cols))
    for stage in stages:
        cells = []
        for c, v, a in cols:
            row = by_key.get((c, v, a, stage))
            if row is None:
                cells.append("not run")
            else:
                sd = " ± %s" % pp(row.success["sd"]) if row.success["sd"] is not None else ""
                cells.append("%s%s (%d)" % (mr.pct(row.success["mean"]), sd, row.n))
        L.append("| %s | %s |" % (mr.md(stage), " | ".join(cells)))
    L.append("")
    L.append("Success = the share of test episodes that reached the goal, one value per seed (job); the interval "
             "is the 95% interval of the mean over seeds from `merged/table.json` (not a Wilson interval over "
             "episodes). Path ratios are the seeds' mean path length over the motion-model optimum, over "
             "successful episodes.")
    if any(r.success["ci95"] is not None and (r.success["ci95"][0] < 0.0 or r.success["ci95"][1] > 1.0)
           for r in sw.rows):
        L.append("An interval that reaches beyond [0, 100]% is shown as `qplan merge` computed it (an interval "
                 "over few seeds can), not clipped.")
    L.append("")

    for stage in stages:
        L.append("## %s `%s`" % (axis_stage.capitalize(), mr.md(stage)))
        L.append("")
        ref = mr.PAPER_REFS.get(stage) if sw.command == "curriculum" else None
        if ref:
            L.append("Paper counterpart: %s (parameters), %s (curve)." % (ref["table"], ref["curve"]))
            L.append("")
        L.extend(stage_table(sw, stage))
        L.append("")
        if stage in figures:
            L.append("![%s %s: evaluation success per round, mean and min–max band over seeds](%s)"
                     % (axis_stage.capitalize(), mr.md(stage), rel(figures[stage])))
            L.append("")
            L.append("*" + curve_caption(sw, stage) + "*")
            L.append("")
        L.append("Job folders (relative to the sweep folder):")
        L.append("")
        for row in sw.rows:
            if row.stage != stage:
                continue
            where = row.dirs if row.dirs is not None else ["jobs/%s" % j for j in row.jobs]
            L.append("- %s: %s" % (mr.md(row_label(sw, row)),
                                   ", ".join("`%s`" % mr.md(d.replace(os.sep, "/")) for d in where)))
        L.append("")

    L.append("## Consistency checks")
    L.append("")
    L.append("The script checks each row's mean and standard deviation against its per-seed values, and each "
             "seed's value against the `summary.json` of its job folder.")
    L.append("")
    if warnings:
        for w in warnings:
            L.append("- %s" % mr.md(w))
    else:
        L.append("All checks passed.")
    L.append("")
    L.append("## How to redraw")
    L.append("")
    L.append("From the repository root, with the sweep folder as DIR:")
    L.append("")
    L.append("    /usr/bin/python3 scripts/report/sweep_report.py DIR")
    L.append("")
    return "\n".join(L)


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="sweep_report.py",
        description="Markdown report over the seeds of a qplan sweep (DIR/merged/report.md + figures).")
    parser.add_argument("dir", metavar="DIR", help="sweep folder (has sweep.json and merged/table.json)")
    args = parser.parse_args(argv)
    directory = args.dir
    out_dir = os.path.join(directory, "merged")

    warnings = []
    try:
        if not os.path.isdir(directory):
            raise InputError("%s: not a directory (expected a sweep folder with sweep.json)" % directory)
        sw = load_sweep(directory)
        load_table(sw, warnings)
        load_curves(sw, warnings)
    except InputError as e:
        print("sweep_report: error: %s" % e, file=sys.stderr)
        return 2
    for w in warnings:
        print("sweep_report: warning: %s" % w, file=sys.stderr)
    stages = stage_order(sw)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figures_dir = os.path.join(out_dir, "figures")
    try:
        os.makedirs(figures_dir, exist_ok=True)
        tmp = tempfile.mkdtemp(prefix=".sweep_report-", dir=out_dir)
    except OSError as e:
        print("sweep_report: error: %s: cannot create: %s" % (figures_dir, e), file=sys.stderr)
        return 2
    try:
        figures, used, staged = {}, set(), []
        for stage in stages:
            if not any(r.stage == stage and r.curves is not None for r in sw.rows):
                continue
            base = mr.safe_name(stage)
            name, k = base, 2
            while name in used:
                name, k = "%s_%d" % (base, k), k + 1
            used.add(name)
            tmp_curve = os.path.join(tmp, "curve_%s.png" % name)
            final_curve = os.path.join(figures_dir, "curve_%s.png" % name)
            plot_stage(plt, sw, stage, tmp_curve)
            staged.append((tmp_curve, final_curve))
            figures[stage] = final_curve
        text = build_report(sw, stages, figures, warnings, out_dir)
        mr.commit_report(tmp, out_dir, text, staged)
    except OSError as e:
        print("sweep_report: error: writing the report in %s: %s" % (out_dir, e), file=sys.stderr)
        return 2
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("sweep_report: wrote %s (%d figure%s)" % (os.path.join(out_dir, "report.md"), len(figures),
                                                    "" if len(figures) == 1 else "s"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
