"""Tests for scripts/report/sweep_report.py (standard library unittest only).

Run from the repository root:
    /usr/bin/python3 -m unittest discover -s tests/report
"""

import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(REPO, "scripts", "report")
SCRIPT = os.path.join(SCRIPTS, "sweep_report.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
ALGORITHMS = ("double_bp_q", "double_q_tabular")
STAGES = ("empty", "sparse")
SEEDS = (1, 2, 3)
T_975 = {1: 12.706204736174707, 2: 4.302652729911275}  # Student t quantiles, df = n - 1

# Test success per (algorithm, stage), one value per seed.  Tabular on sparse fails every task with
# seed 3, so its path ratio is null there.
SUCCESS = {
    ("double_bp_q", "empty"): (0.75, 0.70, 0.60),
    ("double_bp_q", "sparse"): (0.50, 0.55, 0.45),
    ("double_q_tabular", "empty"): (0.65, 0.60, 0.80),
    ("double_q_tabular", "sparse"): (0.30, 0.20, 0.0),
}
RATIO = {
    ("double_bp_q", "empty"): (1.10, 1.12, 1.14),
    ("double_bp_q", "sparse"): (1.20, 1.25, 1.30),
    ("double_q_tabular", "empty"): (1.05, 1.07, 1.09),
    ("double_q_tabular", "sparse"): (1.40, 1.50, None),
}
PAPER = {"empty": {"double_bp_q": {"success": 0.9, "text": "> 90% late in training"},
                   "double_q_tabular": {"success": None, "text": "unstable after ~40 rounds"}},
         "sparse": {"double_bp_q": {"success": 0.76, "text": "76% on varied maps"}}}


def job_id(seed, alg):
    return "curriculum-paper-s%d-%s-%08x" % (seed, alg, 0x1a2b3c00 + seed)


def curve_value(alg, stage, seed, r):
    """eval_success_rate of round r: a different slope per seed."""
    offset = (0.1 if alg == "double_bp_q" else 0.0) + (0.0 if stage == "empty" else 0.05)
    return min(1.0, round(0.05 * r * seed + offset, 6))


def rounds_of(seed):
    return range(1, 6) if seed != 3 else range(1, 5)  # seed 3 stopped a round early


def stats(values):
    present = [v for v in values if v is not None]
    if not present:
        return {"values": list(values), "mean": None, "sd": None, "ci95": None}
    mean = sum(present) / len(present)
    if len(present) < 2:
        return {"values": list(values), "mean": mean, "sd": None, "ci95": None}
    sd = math.sqrt(sum((v - mean) ** 2 for v in present) / (len(present) - 1))
    half = T_975[len(present) - 1] * sd / math.sqrt(len(present))
    return {"values": list(values), "mean": mean, "sd": sd, "ci95": [mean - half, mean + half]}


def write_stage_run(run_dir, success, ratio, rounds, curve):
    os.makedirs(run_dir, exist_ok=True)
    n = 20
    summary = {"rounds": len(rounds), "train_wall_seconds": 1.0, "best_round": rounds[-1],
               "test": {"episodes": n, "success_rate": success, "success_ci95": [max(0.0, success - 0.2),
                                                                                 min(1.0, success + 0.2)],
                        "collision_rate": 1.0 - success, "truncation_rate": 0.0, "deadlock_rate": 0.0,
                        "path_length_mean": 10.0 if ratio is not None else None, "path_ratio_mean": ratio}}
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(run_dir, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["round", "learn_calls", "env_steps", "episodes", "epsilon", "eval_success_rate",
                    "mean_loss", "wall_seconds"])
        for r, s in zip(rounds, curve):
            w.writerow([r, 50 * r, 3000 + 50 * r, 10 * r, "0.5", "%.6f" % s, "0.5", "%.3f" % (0.1 * r)])


def write_sweep(root, missing=(), failed=()):
    """A 3-seed x 2-algorithm x 2-stage curriculum sweep, one job per (seed, algorithm)."""
    jobs = []
    for seed in SEEDS:
        for alg in ALGORITHMS:
            jid = job_id(seed, alg)
            jobs.append({"id": jid, "command": "curriculum", "config": "/abs/repo/configs/paper/curriculum.yaml",
                         "config_label": "paper", "variant": "base", "algorithm": alg, "seed": seed,
                         "task_set": "", "planner": "", "shard": 0, "shards": 1,
                         "args": ["curriculum", "/abs/repo/configs/paper/curriculum.yaml", "--out",
                                  os.path.join(root, "jobs", jid)]})
    os.makedirs(os.path.join(root, "merged"), exist_ok=True)
    with open(os.path.join(root, "sweep.json"), "w") as f:
        json.dump({"name": "paper-3seeds", "sweep_file": "/abs/repo/configs/sweeps/paper-3seeds.yaml",
                   "command": "curriculum", "jobs": jobs}, f, indent=1)
    rows = []
    gone = set(missing) | set(failed)
    for stage in STAGES:
        for alg in ALGORITHMS:
            seeds, ids, dirs, succ, ratio = [], [], [], [], []
            for k, seed in enumerate(SEEDS):
                jid = job_id(seed, alg)
                if jid in gone:
                    continue
                rel = "jobs/%s/%s/%s" % (jid, alg, stage)
                rounds = list(rounds_of(seed))
                write_stage_run(os.path.join(root, rel), SUCCESS[(alg, stage)][k], RATIO[(alg, stage)][k], rounds,
                                [curve_value(alg, stage, seed, r) for r in rounds])
                seeds.append(seed)
                ids.append(jid)
                dirs.append(rel)
                succ.append(SUCCESS[(alg, stage)][k])
                ratio.append(RATIO[(alg, stage)][k])
            rows.append({"config": "paper", "variant": "base", "algorithm": alg, "stage": stage,
                         "n": len(seeds), "seeds": seeds, "jobs": ids, "dirs": dirs,
                         "success": stats(succ), "path_ratio": stats(ratio)})
    table = {"command": "curriculum", "rows": rows, "paper": PAPER, "missing": list(missing),
             "failed": list(failed)}
    with open(os.path.join(root, "merged", "table.json"), "w") as f:
        json.dump(table, f, indent=1)
    return root


def run_script(*args, script=SCRIPT):
    return subprocess.run([sys.executable, script] + list(args), capture_output=True, text=True, timeout=300)


def edit_json(path, fn):
    with open(path) as f:
        data = json.load(f)
    fn(data)
    with open(path, "w") as f:
        json.dump(data, f)


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def table_rows(text, stage):
    """The table lines of one stage section."""
    section = text.split("## Stage `%s`" % stage, 1)[1].split("\n## ", 1)[0]
    return [l for l in section.splitlines() if l.startswith("| paper | base |")]


class SweepReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sweep_report_test-")
        cls.dir = write_sweep(os.path.join(cls.tmp, "sweep"))
        cls.result = run_script(cls.dir)
        cls.out = os.path.join(cls.dir, "merged")
        path = os.path.join(cls.out, "report.md")
        cls.text = read(path) if os.path.exists(path) else ""

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_status_and_no_warnings(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertNotIn("warning", self.result.stderr)
        self.assertIn("All checks passed.", self.text)

    def test_header_names_the_sweep(self):
        self.assertIn("# Sweep report: `paper-3seeds`", self.text)
        self.assertIn("file `configs/sweeps/paper-3seeds.yaml`", self.text)
        self.assertIn("base command: `qplan curriculum`", self.text)
        self.assertIn("jobs: 6 (6 merged, 0 missing, 0 failed)", self.text)
        self.assertIn("seeds: 1, 2, 3", self.text)
        self.assertIn("`paper` (`configs/paper/curriculum.yaml`)", self.text)
        self.assertNotIn("Partial merge", self.text)

    def test_no_absolute_path_in_report(self):
        self.assertNotIn("/abs/", self.text)
        self.assertNotIn(self.tmp, self.text)

    def test_stage_rows_mean_sd_interval_and_seeds(self):
        for stage in STAGES:
            rows = table_rows(self.text, stage)
            self.assertEqual(len(rows), len(ALGORITHMS), self.text)
            for alg, line in zip(ALGORITHMS, rows):
                s = stats(SUCCESS[(alg, stage)])
                cells = [c.strip() for c in line.strip("|").split("|")]
                self.assertEqual(cells[3], "3")
                self.assertEqual(cells[4], "**%.1f%%** ± %.1f pp" % (100 * s["mean"], 100 * s["sd"]), line)
                self.assertEqual(cells[5], "[%.1f, %.1f]%%" % (100 * s["ci95"][0], 100 * s["ci95"][1]), line)
                self.assertEqual(cells[6], ", ".join("seed %d: %.1f%%" % (seed, 100 * v)
                                                     for seed, v in zip(SEEDS, SUCCESS[(alg, stage)])), line)
        # Double BP Q on empty: mean 68.3%, sd 7.6 pp; the paper says 90%.
        line = table_rows(self.text, "empty")[0]
        self.assertIn("| **68.3%** ± 7.6 pp |", line)
        self.assertIn("| > 90% late in training | -21.7 pp |", line)
        # tabular on empty: the paper gives a text but no number.
        self.assertIn("| unstable after ~40 rounds | — |", table_rows(self.text, "empty")[1])

    def test_path_ratio_over_seeds_with_a_success(self):
        line = table_rows(self.text, "sparse")[1]  # tabular, seed 3 solved nothing
        self.assertIn("| 1.450 ± 0.071 (2 of 3 seeds) |", line)
        self.assertIn("| 1.120 ± 0.020 |", table_rows(self.text, "empty")[0])
        # sparse: no paper entry for tabular
        self.assertTrue(line.endswith("| — | — |"), line)

    def test_headline_table(self):
        self.assertIn("| stage | Double BP Q | tabular Double Q |", self.text)
        self.assertIn("| empty | 68.3% ± 7.6 pp (3) | 68.3% ± 10.4 pp (3) |", self.text)

    def test_figures_exist_relative_and_png(self):
        refs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", self.text)
        self.assertEqual(refs, ["figures/curve_empty.png", "figures/curve_sparse.png"])
        for ref in refs:
            data = read(os.path.join(self.out, ref), "rb")
            self.assertEqual(data[:8], PNG_SIGNATURE)
            self.assertGreater(len(data), 10000)
        self.assertIn("the shaded band spans the minimum to the maximum over seeds", self.text)
        # seeds 1 and 2 ran 5 rounds, seed 3 four: rounds 1-4 are common.
        self.assertIn("Double BP Q: 3 seeds with 5, 5, 4 rounds, rounds 1–4 drawn (4 common to all seeds)", self.text)

    def test_job_folders_listed_relative(self):
        self.assertIn("`jobs/%s/double_bp_q/empty`" % job_id(1, "double_bp_q"), self.text)

    def test_no_temporary_files_left(self):
        self.assertEqual(sorted(os.listdir(self.out)), ["figures", "report.md", "table.json"])
        self.assertEqual(sorted(os.listdir(os.path.join(self.out, "figures"))),
                         ["curve_empty.png", "curve_sparse.png"])

    def test_deterministic(self):
        d = write_sweep(os.path.join(self.tmp, "again"))
        self.assertEqual(run_script(d).returncode, 0)
        first = [read(os.path.join(d, "merged", p), "rb")
                 for p in ("report.md", "figures/curve_empty.png", "figures/curve_sparse.png")]
        self.assertEqual(run_script(d).returncode, 0)
        second = [read(os.path.join(d, "merged", p), "rb")
                  for p in ("report.md", "figures/curve_empty.png", "figures/curve_sparse.png")]
        self.assertEqual(first, second)
        self.assertEqual(first[0], read(os.path.join(self.out, "report.md"), "rb"))  # no folder name in it


class SeedBandTest(unittest.TestCase):
    def setUp(self):
        sys.path.insert(0, SCRIPTS)
        import sweep_report
        self.band = sweep_report.seed_band

    def tearDown(self):
        sys.path.remove(SCRIPTS)

    def test_common_rounds_mean_min_max(self):
        curves = [{1: 0.0, 2: 0.5, 3: 1.0}, {1: 0.2, 2: 0.1, 3: 0.4, 4: 0.9}, {2: 0.3, 3: 0.7}]
        rounds, means, lows, highs = self.band(curves)
        self.assertEqual(rounds, [2, 3])
        for got, want in zip(means, [0.3, 0.7]):
            self.assertAlmostEqual(got, want)
        self.assertEqual(lows, [0.1, 0.4])
        self.assertEqual(highs, [0.5, 1.0])

    def test_no_common_round(self):
        self.assertEqual(self.band([{1: 0.5}, {2: 0.5}]), ([], [], [], []))


class VariantsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sweep_report_var-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_partial_merge_is_noted(self):
        gone_missing, gone_failed = job_id(3, "double_bp_q"), job_id(2, "double_q_tabular")
        d = write_sweep(os.path.join(self.tmp, "partial"), missing=[gone_missing], failed=[gone_failed, "ghost"])
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("failed[1] names ghost, which is not a job of sweep.json", result.stderr)
        text = read(os.path.join(d, "merged", "report.md"))
        self.assertIn("**Partial merge.**", text)
        self.assertIn("- missing (1): `%s`" % gone_missing, text)
        self.assertIn("- failed (2): `%s`, `ghost`" % gone_failed, text)
        self.assertIn("jobs: 6 (4 merged, 1 missing, 2 failed)", text)
        line = table_rows(text, "empty")[0]
        self.assertIn("| Double BP Q | 2 |", line)
        self.assertIn("seed 1: 75.0%, seed 2: 70.0% |", line)
        self.assertIn("| **72.5%** ± 3.5 pp |", line)

    def test_bench_rows_without_dirs_give_a_table_only(self):
        d = os.path.join(self.tmp, "bench")
        os.makedirs(os.path.join(d, "merged"))
        jobs = [{"id": "bench-s%d" % k, "command": "bench", "config": "/x/configs/bench/bench.yaml",
                 "config_label": "bench", "variant": "base", "algorithm": "", "seed": None, "task_set": "",
                 "planner": "", "shard": k, "shards": 2, "args": []} for k in range(2)]
        with open(os.path.join(d, "sweep.json"), "w") as f:
            json.dump({"name": "bench-2shards", "sweep_file": "/x/sweep.yaml", "command": "bench", "jobs": jobs}, f)
        rows = [{"config": "bench", "variant": "base", "algorithm": "grid_astar", "stage": "dense21",
                 "n": 1, "seeds": [None], "jobs": ["bench-s0"], "success": stats([1.0])},
                {"config": "bench", "variant": "base", "algorithm": "rrt_connect", "stage": "maze32",
                 "n": 1, "seeds": [None], "jobs": ["bench-s1"], "success": stats([0.35]),
                 "path_ratio": stats([1.3])}]
        with open(os.path.join(d, "merged", "table.json"), "w") as f:
            json.dump({"command": "bench", "rows": rows, "missing": [], "failed": []}, f)
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = read(os.path.join(d, "merged", "report.md"))
        self.assertIn("## Task set `dense21`", text)
        self.assertIn("| config | variant | planner | n |", text)
        self.assertIn("| bench | base | rrt_connect | 1 | **35.0%** | — | seed —: 35.0% | 1.300 |", text)
        self.assertNotIn("![", text)
        self.assertEqual(os.listdir(os.path.join(d, "merged", "figures")), [])
        self.assertIn("file `sweep.yaml`", text)

    def test_train_sweep_curves_from_the_job_folders(self):
        d = os.path.join(self.tmp, "train")
        os.makedirs(os.path.join(d, "merged"))
        jobs, values = [], (0.5, 0.9)
        for seed, value in zip((7, 8), values):
            jid = "train-empty-s%d" % seed
            jobs.append({"id": jid, "command": "train", "config": "/x/configs/qplan/empty.yaml",
                         "config_label": "qplan", "variant": "base", "algorithm": "", "seed": seed})
            write_stage_run(os.path.join(d, "jobs", jid), value, 1.1, [1, 2, 3], [0.1, 0.2 * seed / 7, value])
        with open(os.path.join(d, "sweep.json"), "w") as f:
            json.dump({"name": "train-2seeds", "sweep_file": "/x/t.yaml", "command": "train", "jobs": jobs}, f)
        row = {"config": "qplan", "variant": "base", "algorithm": "double_bp_q", "stage": "empty", "n": 2,
               "seeds": [7, 8], "jobs": [j["id"] for j in jobs], "dirs": ["jobs/" + j["id"] for j in jobs],
               "success": stats(values), "path_ratio": stats([1.1, 1.1])}
        with open(os.path.join(d, "merged", "table.json"), "w") as f:
            json.dump({"command": "train", "rows": [row], "missing": [], "failed": []}, f)
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = read(os.path.join(d, "merged", "report.md"))
        self.assertIn("## Config file `empty`", text)
        self.assertIn("| config | variant | policy | n |", text)
        # mean 0.7, sd 0.283, t interval over 2 seeds 0.7 ± 12.706 * 0.283 / sqrt(2)
        self.assertIn("| **70.0%** ± 28.3 pp | [-184.1, 324.1]% | seed 7: 50.0%, seed 8: 90.0% |", text)
        self.assertIn("not clipped", text)
        self.assertIn("Double BP Q: 2 seeds with 3, 3 rounds, rounds 1–3 drawn.", text)
        self.assertIn("![Config file empty: evaluation success per round, mean and min–max band over seeds]"
                      "(figures/curve_empty.png)", text)

    def test_installed_layout_imports_make_report_beside_it(self):
        data = os.path.join(self.tmp, "share", "qplan", "report")
        os.makedirs(data)
        for name in ("make_report.py", "sweep_report.py"):
            shutil.copy(os.path.join(SCRIPTS, name), data)
        d = write_sweep(os.path.join(self.tmp, "sweep"))
        result = subprocess.run(["/usr/bin/python3", os.path.join(data, "sweep_report.py"), d],
                                capture_output=True, text=True, timeout=300, cwd=self.tmp)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "merged", "figures", "curve_sparse.png")))
        self.assertEqual(sorted(os.listdir(data)), ["make_report.py", "sweep_report.py"])  # no __pycache__

    def test_row_naming_a_missing_job_is_a_warning(self):
        d = write_sweep(os.path.join(self.tmp, "listed"))
        edit_json(os.path.join(d, "merged", "table.json"),
                  lambda t: t.update(missing=[job_id(2, "double_bp_q")]))
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("rows[0].jobs[1] is %s, which 'missing' lists" % job_id(2, "double_bp_q"), result.stderr)

    def test_summary_disagreeing_with_the_table_is_a_warning(self):
        d = write_sweep(os.path.join(self.tmp, "disagree"))
        path = os.path.join(d, "jobs", job_id(2, "double_bp_q"), "double_bp_q", "sparse", "summary.json")
        edit_json(path, lambda s: s["test"].update(success_rate=0.9))
        table = os.path.join(d, "merged", "table.json")
        edit_json(table, lambda t: t["rows"][0]["success"].update(mean=0.5))
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("%s: test.success_rate is 0.9000, but table.json rows[2].success.values[1] is 0.5500" % path,
                      result.stderr)
        self.assertIn("rows[0].success.mean is 0.5, but the mean of its values is 0.683333", result.stderr)
        text = read(os.path.join(d, "merged", "report.md"))
        self.assertNotIn("All checks passed.", text)
        self.assertIn("test.success_rate is 0.9000", text)


class MalformedInputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sweep_report_bad-")
        self.dir = write_sweep(os.path.join(self.tmp, "sweep"))
        self.table = os.path.join(self.dir, "merged", "table.json")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assertFails(self, *needles):
        result = run_script(self.dir)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        for needle in needles:
            self.assertIn(needle, result.stderr)
        merged = os.path.join(self.dir, "merged")
        self.assertFalse(os.path.exists(os.path.join(merged, "report.md")))
        self.assertEqual([f for f in os.listdir(merged) if f not in ("table.json", "figures")], [])
        return result

    def test_missing_stat_key(self):
        edit_json(self.table, lambda t: t["rows"][1]["success"].pop("mean"))
        self.assertFails(self.table, "rows[1].success.mean", "missing")

    def test_missing_missing_list(self):
        edit_json(self.table, lambda t: t.pop("missing"))
        self.assertFails(self.table, "'missing'")

    def test_values_length_differs_from_n(self):
        edit_json(self.table, lambda t: t["rows"][2]["success"]["values"].pop())
        self.assertFails(self.table, "rows[2].success.values", "n = 3")

    def test_unknown_job(self):
        edit_json(self.table, lambda t: t["rows"][0]["jobs"].__setitem__(1, "no-such-job"))
        self.assertFails(self.table, "rows[0].jobs[1]", "no-such-job")

    def test_command_differs_from_sweep(self):
        edit_json(self.table, lambda t: t.update(command="train"))
        self.assertFails(self.table, "'command'", "sweep.json")

    def test_bad_json(self):
        path = os.path.join(self.dir, "sweep.json")
        with open(path, "a") as f:
            f.write("}{")
        self.assertFails(path, "not valid JSON")

    def test_sweep_job_without_seed_key(self):
        path = os.path.join(self.dir, "sweep.json")
        edit_json(path, lambda s: s["jobs"][4].pop("seed"))
        self.assertFails(path, "jobs[4].seed")

    def test_missing_table(self):
        os.remove(self.table)
        self.assertFails(self.table, "missing")

    def test_dir_without_metrics(self):
        path = os.path.join(self.dir, "jobs", job_id(2, "double_q_tabular"), "double_q_tabular", "sparse",
                            "metrics.csv")
        os.remove(path)
        self.assertFails(path, "missing")

    def test_dir_that_does_not_exist(self):
        edit_json(self.table, lambda t: t["rows"][3]["dirs"].__setitem__(0, "jobs/nowhere"))
        self.assertFails(self.table, "rows[3].dirs[0]", "not a directory")

    def test_metrics_bad_value(self):
        path = os.path.join(self.dir, "jobs", job_id(1, "double_bp_q"), "double_bp_q", "empty", "metrics.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        cells = lines[2].split(",")
        cells[5] = "1.5"
        lines[2] = ",".join(cells)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.assertFails(path, "line 3", "eval_success_rate")

    def test_failure_keeps_previous_report(self):
        self.assertEqual(run_script(self.dir).returncode, 0)
        before = read(os.path.join(self.dir, "merged", "report.md"))
        edit_json(self.table, lambda t: t["rows"][0].pop("stage"))
        result = run_script(self.dir)
        self.assertEqual(result.returncode, 2)
        self.assertIn("rows[0].stage", result.stderr)
        self.assertEqual(read(os.path.join(self.dir, "merged", "report.md")), before)


class RealCurriculaTest(unittest.TestCase):
    """The committed run of record (one seed per config set) laid out as a 1-seed sweep."""

    def test_one_seed_sweep_of_the_run_of_record(self):
        src = os.path.join(REPO, "docs", "results", "curriculum")
        tmp = tempfile.mkdtemp(prefix="sweep_report_real-")
        self.addCleanup(shutil.rmtree, tmp, True)
        d = os.path.join(tmp, "sweep")
        os.makedirs(os.path.join(d, "merged"))
        jobs, rows = [], []
        for label in ("paper", "qplan"):
            cur = json.loads(read(os.path.join(src, label, "curriculum.json")))
            jid = "curriculum-%s-s%d-all" % (label, cur["seed"])
            shutil.copytree(os.path.join(src, label), os.path.join(d, "jobs", jid),
                            ignore=shutil.ignore_patterns("*.gz", "*.qpw", "*.yaml"))
            jobs.append({"id": jid, "command": "curriculum", "config": os.path.join(REPO, cur["config"]),
                         "config_label": label, "variant": "base", "algorithm": "", "seed": cur["seed"]})
            for run in cur["runs"]:
                summary = json.loads(read(os.path.join(src, label, run["dir"], "summary.json")))
                rows.append({"config": label, "variant": "base", "algorithm": run["algorithm"],
                             "stage": run["stage"], "n": 1, "seeds": [summary["seed"]], "jobs": [jid],
                             "dirs": ["jobs/%s/%s" % (jid, run["dir"])],
                             "success": stats([summary["test"]["success_rate"]]),
                             "path_ratio": stats([summary["test"]["path_ratio_mean"]])})
            paper = cur["paper"]
        with open(os.path.join(d, "sweep.json"), "w") as f:
            json.dump({"name": "record-1seed", "sweep_file": os.path.join(REPO, "configs", "x.yaml"),
                       "command": "curriculum", "jobs": jobs}, f)
        with open(os.path.join(d, "merged", "table.json"), "w") as f:
            json.dump({"command": "curriculum", "rows": rows, "paper": paper, "missing": [], "failed": []}, f)
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn("warning", result.stderr)
        text = read(os.path.join(d, "merged", "report.md"))
        self.assertIn("seeds: 1", text)
        for stage in ("empty", "sparse", "dense", "special"):
            self.assertIn("## Stage `%s`" % stage, text)
            data = read(os.path.join(d, "merged", "figures", "curve_%s.png" % stage), "rb")
            self.assertEqual(data[:8], PNG_SIGNATURE)
        # The README's numbers of the run of record: paper set, Double BP Q, empty 74.8% (paper: > 90%).
        self.assertIn("| paper | base | Double BP Q | 1 | **74.8%** | — | seed 1: 74.8% |", text)
        self.assertIn("-15.2 pp", text)
        self.assertIn("| empty | 74.8% (1) | 69.5% (1) | 100.0% (1) | 98.7% (1) |", text)
        self.assertIn("paper · Double BP Q: 1 seed with 494 rounds, rounds 1–494 drawn", text)


if __name__ == "__main__":
    unittest.main()
