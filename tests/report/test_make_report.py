"""Tests for scripts/report/make_report.py (standard library unittest only).

Run from the repository root:
    /usr/bin/python3 -m unittest discover -s tests/report
"""

import csv
import gzip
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
SCRIPT = os.path.join(REPO, "scripts", "report", "make_report.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
ALGORITHMS = ("double_bp_q", "double_q_tabular")
STAGES = (("empty", None), ("sparse", "empty"))
DX = (1, 1, 0, -1, -1, -1, 0, 1)
DY = (0, 1, 1, 1, 0, -1, -1, -1)


# ---------------------------------------------------------------------------
# A tiny, independent motion model to make consistent synthetic episodes.

def occupied(rows, x, y):
    return not (0 <= y < len(rows) and 0 <= x < len(rows[0])) or rows[y][x] == "@"


def step(pose, action):
    x, y, h = pose
    nh = (h + 1 - action) % 8  # 0: turn left and step, 1: forward, 2: turn right and step
    return (x + DX[nh], y + DY[nh], nh)


def rollout(rows, start, goal, policy, max_steps=30):
    poses, actions, seen = [start], [], {start}
    pose = start
    while len(actions) < max_steps:
        action = policy(rows, pose, goal)
        nxt = step(pose, action)
        actions.append(action)
        poses.append(nxt)
        if occupied(rows, nxt[0], nxt[1]):
            return actions, poses, "collision"
        if (nxt[0], nxt[1]) == tuple(goal):
            return actions, poses, "success"
        if nxt in seen:
            return actions, poses, "deadlock"
        seen.add(nxt)
        pose = nxt
    return actions, poses, "truncated"


def greedy(rows, pose, goal):
    best = None
    for a in (0, 1, 2):
        x, y, _ = step(pose, a)
        if occupied(rows, x, y):
            continue
        d = math.hypot(goal[0] - x, goal[1] - y)
        if best is None or d < best[0] - 1e-12:
            best = (d, a)
    return 1 if best is None else best[1]


def forward(rows, pose, goal):
    return 1


def wilson(p, n, z=1.959963984540054):
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return [centre - half, centre + half]


def make_map(obstacles, w=7, h=7):
    return ["".join("@" if (x, y) in obstacles else "." for x in range(w)) for y in range(h)]


# seed -> (obstacles, start, goal).  In "sparse", seed 12 has one obstacle on the
# straight line and Double BP Q (greedy) solves it; seed 13 has more obstacles on
# the line, but Double BP Q (forced forward) fails there; 10 and 11 have none near it.
TASKS = {
    "empty": {
        1: (set(), (0, 0, 1), (5, 5)),
        2: (set(), (6, 1, 4), (0, 1)),
        3: (set(), (1, 5, 6), (1, 0)),
    },
    "sparse": {
        10: (set(), (0, 1, 0), (6, 1)),
        11: ({(0, 6), (6, 6)}, (0, 3, 0), (6, 3)),
        12: ({(3, 3)}, (0, 3, 0), (6, 3)),
        13: ({(3, 3), (4, 3), (2, 3)}, (0, 3, 0), (6, 3)),
    },
}


def policy_for(alg, stage, seed):
    if alg == "double_q_tabular":
        return greedy if stage == "empty" else forward
    return forward if seed == 13 else greedy


def write_run(run_dir, alg, stage, seed=0, seed_offset=0, width=7):
    os.makedirs(run_dir, exist_ok=True)
    episodes = []
    kind = stage if stage in TASKS else "sparse"
    for base_seed, (obstacles, start, goal) in sorted(TASKS[kind].items()):
        s = base_seed + seed_offset
        rows = make_map(obstacles, w=width)
        actions, poses, outcome = rollout(rows, start, goal, policy_for(alg, kind, base_seed))
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
        episodes.append({"seed": s, "map": rows, "corner_cutting": "allow", "start": list(start),
                         "goal": list(goal), "actions": actions, "poses": [list(p) for p in poses],
                         "outcome": outcome, "path_length": length,
                         "optimal_length": math.hypot(goal[0] - start[0], goal[1] - start[1])})
    with gzip.open(os.path.join(run_dir, "test_episodes.jsonl.gz"), "wt", encoding="utf-8") as f:
        for ep in episodes:
            f.write(json.dumps(ep) + "\n")
    n = len(episodes)
    rate = lambda o: sum(e["outcome"] == o for e in episodes) / n
    succ = [e for e in episodes if e["outcome"] == "success"]
    summary = {
        "seed": seed, "rounds": 5, "learn_calls": 250, "env_steps": 3250, "train_wall_seconds": 1.5,
        "best_round": 4,
        "test": {"episodes": n, "success_rate": rate("success"), "success_ci95": wilson(rate("success"), n),
                 "collision_rate": rate("collision"), "truncation_rate": rate("truncated"),
                 "deadlock_rate": rate("deadlock"),
                 "path_length_mean": sum(e["path_length"] for e in succ) / len(succ) if succ else None,
                 "path_steps_mean": sum(len(e["actions"]) for e in succ) / len(succ) if succ else None,
                 "path_ratio_mean": 1.05 if succ else None, "path_ratio_max": 1.2 if succ else None,
                 "path_steps_ratio_mean": 1.02 if succ else None, "wall_seconds": 0.01},
    }
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(run_dir, "metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["round", "learn_calls", "env_steps", "episodes", "epsilon", "eval_success_rate",
                    "mean_loss", "wall_seconds"])
        for r in range(1, 6):
            w.writerow([r, 50 * r, 3000 + 50 * r, 10 * r, "%.6f" % (0.05 * r),
                        "%.6f" % min(1.0, 0.2 * r if alg == "double_bp_q" else 0.15 * r), "0.5", "%.3f" % (0.3 * r)])


def write_curriculum(root, name, stages=STAGES, seed_offset=0, width=7):
    os.makedirs(root, exist_ok=True)
    runs = []
    for alg in ALGORITHMS:
        for stage, _ in stages:
            rel = "%s/%s" % (alg, stage)
            write_run(os.path.join(root, alg, stage), alg, stage, seed_offset=seed_offset, width=width)
            runs.append({"algorithm": alg, "stage": stage, "dir": rel, "train_wall_seconds": 1.5})
    cur = {
        "name": name, "config": "configs/%s/curriculum.yaml" % name,
        "command": "qplan curriculum configs/%s/curriculum.yaml --out %s" % (name, root),
        "seed": 0, "algorithms": list(ALGORITHMS),
        "stages": [{"name": s, "parent": p, "config": "configs/%s/%s.yaml" % (name, s)} for s, p in stages],
        "paper": {"empty": {"double_bp_q": {"success": 0.9, "text": "> 90% success late in training"},
                            "double_q_tabular": {"success": None, "text": "unstable after ~40 rounds"}},
                  "sparse": {"double_bp_q": {"success": 0.76, "text": "76% on varied maps"},
                             "double_q_tabular": {"success": 0.65, "text": "65%"}}},
        "runs": runs,
        "total_wall_seconds": {"double_bp_q": 100.0, "double_q_tabular": 4000.0},
    }
    with open(os.path.join(root, "curriculum.json"), "w") as f:
        json.dump(cur, f, indent=1)
    return root


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True, timeout=300)


def edit_json(path, fn):
    with open(path) as f:
        data = json.load(f)
    fn(data)
    with open(path, "w") as f:
        json.dump(data, f)


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="make_report_test-")
        cls.paper = write_curriculum(os.path.join(cls.tmp, "cur-paper"), "paper")
        cls.qplan = write_curriculum(os.path.join(cls.tmp, "cur-qplan"), "qplan")
        cls.out = os.path.join(cls.tmp, "report")
        cls.result = run_script(cls.paper, cls.qplan, "--out", cls.out)
        report = os.path.join(cls.out, "report.md")
        cls.text = ""
        if os.path.exists(report):
            with open(report, encoding="utf-8") as f:
                cls.text = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_status(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertNotIn("warning", self.result.stderr)

    def test_mentions_every_stage_algorithm_and_set(self):
        for stage, _ in STAGES:
            self.assertIn("## Stage `%s`" % stage, self.text)
        for name in ("Double BP Q", "tabular Double Q", "paper", "qplan"):
            self.assertIn(name, self.text)
        self.assertIn("qplan curriculum configs/paper/curriculum.yaml", self.text)
        self.assertIn("76% on varied maps", self.text)
        self.assertIn("All checks passed.", self.text)
        self.assertIn("configs/qplan/sparse.yaml", self.text)

    def test_stage_table_rows(self):
        # One row per (config set, algorithm) in each stage table: 2 stages x 2 sets x 2 algorithms.
        rows = [l for l in self.text.splitlines()
                if re.match(r"\| (paper|qplan) \| (Double BP Q|tabular Double Q) \|", l)]
        self.assertEqual(len(rows), 8)
        # sparse, paper set, Double BP Q: 3 of 4 tasks solved, paper says 76%.
        self.assertTrue(any("**75.0%**" in l and "76% on varied maps" in l and "-1.0 pp" in l for l in rows))

    def test_images_exist_and_are_png(self):
        refs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", self.text)
        self.assertEqual(len(refs), 2 * len(STAGES))
        for ref in refs:
            self.assertFalse(os.path.isabs(ref), ref)
            self.assertTrue(ref.startswith("figures/"), ref)
            path = os.path.join(self.out, ref)
            self.assertTrue(os.path.isfile(path), path)
            with open(path, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], PNG_SIGNATURE, path)
            self.assertGreater(len(data), 10000, path)
        for stage, _ in STAGES:
            self.assertIn("figures/curve_%s.png" % stage, refs)
            self.assertIn("figures/paths_%s.png" % stage, refs)

    def test_no_temporary_files_left(self):
        self.assertEqual(sorted(os.listdir(self.out)), ["figures", "report.md"])

    def test_example_task_choice(self):
        # Seed 13 has the most obstacles on the line but Double BP Q failed there;
        # seed 12 is the best task it solved, and it is the same task in both sets.
        self.assertIn("seed 12 in every config set, the same task (1 obstacle cell within", self.text)
        self.assertIn("`paper`: Double BP Q success, tabular Double Q collision", self.text)
        self.assertIn("`qplan`: Double BP Q success, tabular Double Q collision", self.text)

    def test_default_out_is_first_dir_and_deterministic(self):
        d = os.path.join(self.tmp, "single")
        write_curriculum(d, "paper")
        first = run_script(d)
        self.assertEqual(first.returncode, 0, first.stderr)
        with open(os.path.join(d, "report.md")) as f:
            text1 = f.read()
        second = run_script(d)
        self.assertEqual(second.returncode, 0, second.stderr)
        with open(os.path.join(d, "report.md")) as f:
            self.assertEqual(text1, f.read())
        self.assertIn("`paper`: seed 12 (1 obstacle cell", text1)
        self.assertIn("outcomes: Double BP Q success, tabular Double Q collision", text1)

    def test_same_task_under_other_seeds(self):
        # Tasks are matched across sets by content (map, start, goal), not by seed.
        other = write_curriculum(os.path.join(self.tmp, "cur-shifted"), "shifted", seed_offset=100)
        out = os.path.join(self.tmp, "report-shifted")
        result = run_script(self.paper, other, "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        self.assertIn("the same task in every config set (`paper` seed 12, `shifted` seed 112)", text)

    def test_sets_with_different_tasks_and_stages(self):
        # The second set has other tasks (wider maps, other seeds) and one more stage.
        other = write_curriculum(os.path.join(self.tmp, "cur-other"), "other",
                                 stages=STAGES + (("special", "empty"),), seed_offset=100, width=8)
        out = os.path.join(self.tmp, "report-other")
        result = run_script(self.paper, other, "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        self.assertIn("`paper`: seed 12 (", text)
        self.assertIn("`other`: seed 112 (", text)
        self.assertIn("Each config set has its own task", text)
        self.assertIn("## Stage `special` (initialised from `empty`)", text)
        self.assertIn("Not run by: `paper`.", text)
        self.assertRegex(text, r"\| special \| not run \| not run \| 75\.0% \| 50\.0% \|")
        for ref in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text):
            with open(os.path.join(out, ref), "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE)

    def test_zero_successes_show_no_path_means(self):
        d = write_curriculum(os.path.join(self.tmp, "cur-zero"), "zero")
        path = os.path.join(d, "double_q_tabular", "sparse", "summary.json")

        def zero(data):  # a writer may leave 0.0 in means over no success
            data["test"].update(success_rate=0.0, success_ci95=wilson(0.0, 4), path_length_mean=0.0,
                                path_ratio_mean=0.0, path_steps_mean=0.0, path_ratio_max=0.0)
            data["best_round"] = 0
        edit_json(path, zero)
        result = run_script(d)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("success in 2 of 4 episodes", result.stderr)  # the dump disagrees: a warning
        with open(os.path.join(d, "report.md")) as f:
            text = f.read()
        row = [l for l in text.splitlines() if l.startswith("| zero | tabular Double Q | **0.0%**")]
        self.assertEqual(len(row), 1, text)
        self.assertIn("| — | — |", row[0])
        self.assertIn("success in 2 of 4 episodes", text)


class MalformedInputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="make_report_bad-")
        self.dir = write_curriculum(os.path.join(self.tmp, "cur"), "paper")
        self.out = os.path.join(self.tmp, "out")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assertFails(self, *needles):
        result = run_script(self.dir, "--out", self.out)
        self.assertNotEqual(result.returncode, 0)
        self.assertNotIn("Traceback", result.stderr)
        for needle in needles:
            self.assertIn(needle, result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.out, "report.md")))
        if os.path.isdir(self.out):  # no temporary files or figures left behind
            self.assertEqual([f for f in os.listdir(self.out) if f != "figures"], [])
        return result

    def test_missing_summary(self):
        os.remove(os.path.join(self.dir, "double_q_tabular", "sparse", "summary.json"))
        self.assertFails(os.path.join("double_q_tabular", "sparse", "summary.json"), "missing")

    def test_missing_summary_key(self):
        path = os.path.join(self.dir, "double_bp_q", "empty", "summary.json")
        edit_json(path, lambda d: d["test"].pop("success_rate"))
        self.assertFails(path, "test.success_rate")

    def test_missing_curriculum_key(self):
        path = os.path.join(self.dir, "curriculum.json")
        edit_json(path, lambda d: d.pop("total_wall_seconds"))
        self.assertFails(path, "total_wall_seconds")

    def test_missing_curriculum(self):
        os.remove(os.path.join(self.dir, "curriculum.json"))
        self.assertFails(os.path.join(self.dir, "curriculum.json"))

    def test_missing_run(self):
        path = os.path.join(self.dir, "curriculum.json")
        edit_json(path, lambda d: d["runs"].pop())
        self.assertFails(path, "double_q_tabular", "sparse")

    def test_metrics_missing_column(self):
        path = os.path.join(self.dir, "double_bp_q", "sparse", "metrics.csv")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text.replace("eval_success_rate", "success"))
        self.assertFails(path, "eval_success_rate")

    def test_episode_missing_key(self):
        path = os.path.join(self.dir, "double_bp_q", "sparse", "test_episodes.jsonl.gz")
        with gzip.open(path, "rt") as f:
            lines = f.read().splitlines()
        ep = json.loads(lines[1])
        del ep["poses"]
        lines[1] = json.dumps(ep)
        with gzip.open(path, "wt") as f:
            f.write("\n".join(lines) + "\n")
        self.assertFails(path, "line 2", "poses")

    def test_episode_not_json(self):
        path = os.path.join(self.dir, "double_q_tabular", "empty", "test_episodes.jsonl.gz")
        with gzip.open(path, "at") as f:
            f.write("{not json\n")
        self.assertFails(path, "line 4")

    def test_dump_not_gzip(self):
        path = os.path.join(self.dir, "double_q_tabular", "empty", "test_episodes.jsonl.gz")
        with open(path, "w") as f:
            f.write("{}\n")
        self.assertFails(path)

    def test_same_seed_different_task(self):
        path = os.path.join(self.dir, "double_q_tabular", "sparse", "test_episodes.jsonl.gz")
        with gzip.open(path, "rt") as f:
            eps = [json.loads(l) for l in f]
        eps[0]["goal"] = [5, 5]
        with gzip.open(path, "wt") as f:
            f.write("".join(json.dumps(e) + "\n" for e in eps))
        self.assertFails(path, "seed %d" % eps[0]["seed"])

    def test_failure_keeps_previous_report(self):
        os.makedirs(self.out)
        with open(os.path.join(self.out, "report.md"), "w") as f:
            f.write("old\n")
        os.remove(os.path.join(self.dir, "double_bp_q", "empty", "metrics.csv"))
        result = run_script(self.dir, "--out", self.out)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("metrics.csv", result.stderr)
        with open(os.path.join(self.out, "report.md")) as f:
            self.assertEqual(f.read(), "old\n")


if __name__ == "__main__":
    unittest.main()
