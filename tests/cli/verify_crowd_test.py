#!/usr/bin/env python3
"""Tests of scripts/verify_crowd_episodes.py (stdlib unittest, run by ctest as
verify_crowd.*): hand-built crowd dumps whose numbers are worked out below by
hand, run through the verifier as a user runs it (exit code, summary line,
the message naming file and line).

  ValidDumps     a success, a collision with a human, a collision with a wall
                 and a truncated unicycle episode pass, also gzip-compressed,
                 and a success with a human replaced mid-episode;
  Corruptions    each kind of lie is a failed episode (exit 1) whose message
                 says what is wrong;
  UnusableInput  a missing file, a line that is not JSON, a corrupt or fake
                 gzip file: exit 2 naming the file (and line).
"""
import copy
import gzip
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

VERIFIER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                        "verify_crowd_episodes.py")


def crowd(robot, poses, velocities, humans=(), human_rows=None, walls=(), dt=0.25,
          time_limit=25.0, collision=None):
    steps = len(velocities)
    return {
        "scenario": "circle_crossing", "dt": dt, "time_limit": time_limit,
        "discomfort_distance": 0.2, "robot": robot, "walls": [list(w) for w in walls],
        "humans": [{"radius": 0.3, "model": m} for m in humans],
        "robot_poses": poses, "robot_velocities": velocities,
        "human_positions": human_rows if human_rows is not None else [[] for _ in range(steps + 1)],
        "collision": collision,
    }


def holonomic(goal):
    return {"radius": 0.3, "preferred_speed": 1.0, "kinematics": "holonomic",
            "goal": goal, "goal_tolerance": 0.3}


def success_episode():
    """From (0, 0) up +y at 1 m/s to the goal (0, 2): pose 7 (y = 1.75) is the
    first within 0.3 of it. Human 0 stands at (0.75, 1): the robot's segment
    comes within 0.75 of it in steps 3 and 4 (separation 0.15) and within
    hypot(0.75, 0.25) in steps 2 and 5 (separation 0.1906 < 0.2): discomfort
    in 4 of 7 steps. Human 1 walks down x = -1 at 1 m/s from y = 3; the
    relative motion passes 1 m from the robot (separation 0.4)."""
    poses = [[0.0, 0.25 * k, math.pi / 2] for k in range(8)]
    rows = [[0.75, 1.0, -1.0, 3.0 - 0.25 * k] for k in range(8)]
    return {
        "seed": 11, "outcome": "success", "path_length": 1.75,
        "metrics": {"navigation_time": 1.75, "path_length": 1.75, "min_separation": 0.15,
                    "discomfort_rate": 4 / 7, "time_ratio": 0.875,
                    "collision_human": 0, "collision_wall": 0},
        "crowd": crowd(holonomic([0.0, 2.0]), poses, [[0.0, 1.0]] * 7, ["orca", "linear"], rows),
    }


def human_collision_episode():
    """Up +y towards (0, 4); a human stands at (0, 1.5). Step 3 (y 0.75 -> 1)
    ends 0.5 from it, under the 0.6 of both radii; step 2 keeps 0.75.
    Separations 0.65, 0.4, 0.15, -0.1: discomfort 2 of 4."""
    poses = [[0.0, 0.25 * k, math.pi / 2] for k in range(5)]
    return {
        "seed": 12, "outcome": "collision", "path_length": 1.0,
        "metrics": {"navigation_time": 1.0, "path_length": 1.0, "min_separation": -0.1,
                    "discomfort_rate": 0.5, "time_ratio": 0.25,
                    "collision_human": 1, "collision_wall": 0},
        "crowd": crowd(holonomic([0.0, 4.0]), poses, [[0.0, 1.0]] * 4, ["social_force"],
                       [[0.0, 1.5]] * 5, collision={"with": "human", "index": 0}),
    }


def unicycle(goal):
    return {"radius": 0.3, "preferred_speed": 1.0, "kinematics": "unicycle",
            "max_rotation": 0.785, "goal": goal, "goal_tolerance": 0.3}


def wall_collision_episode():
    """A unicycle along +x at 1 m/s; the wall [1, -1, 2, 1] is 0.25 from the
    segment of step 2 (x 0.5 -> 0.75), under the 0.3 radius; step 1 keeps 0.5.
    Walls 0 and 1 are far away."""
    poses = [[0.25 * k, 0.0, 0.0] for k in range(4)]
    return {
        "seed": 13, "outcome": "collision", "path_length": 0.75,
        "metrics": {"navigation_time": 0.75, "path_length": 0.75, "discomfort_rate": 0.0,
                    "time_ratio": 0.1875, "collision_human": 0, "collision_wall": 1},
        "crowd": crowd(unicycle([4.0, 0.0]), poses, [[1.0, 0.0]] * 3,
                       walls=[[-5, 5, 5, 6], [1.0, -1.0, 2.0, 1.0]],
                       collision={"with": "wall", "index": 1}),
    }


def truncated_episode():
    """A unicycle turning 0.5 rad a step at 0.5 m/s, 4 steps of 0.25 s = the
    1 s time limit; the goal (10, 0) is never reached. No humans: no
    min_separation. path 4 * 0.125 = 0.5, time ratio 1 / (10 / 1)."""
    poses = [[0.0, 0.0, 0.0]]
    velocities = []
    for k in range(1, 5):
        yaw = 0.5 * k
        v = [0.5 * math.cos(yaw), 0.5 * math.sin(yaw)]
        x, y, _ = poses[-1]
        poses.append([x + 0.25 * v[0], y + 0.25 * v[1], yaw])
        velocities.append(v)
    return {
        "seed": 14, "outcome": "truncated", "path_length": 0.5,
        "metrics": {"navigation_time": 1.0, "path_length": 0.5, "min_separation": None,
                    "discomfort_rate": 0.0, "time_ratio": 0.1,
                    "collision_human": 0, "collision_wall": 0},
        "crowd": crowd(unicycle([10.0, 0.0]), poses, velocities, time_limit=1.0),
    }


def all_valid():
    return [success_episode(), human_collision_episode(), wall_collision_episode(),
            truncated_episode()]


class VerifierCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="verify_crowd_")
        self.addCleanup(self.tmp.cleanup)

    def write(self, name, lines, compress=False):
        path = os.path.join(self.tmp.name, name)
        text = "".join((line if isinstance(line, str) else json.dumps(line)) + "\n"
                       for line in lines)
        if compress:
            with gzip.open(path, "wt", encoding="utf-8") as f:
                f.write(text)
        else:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return path

    def verify(self, path, *extra):
        result = subprocess.run([sys.executable, VERIFIER, path] + list(extra),
                                capture_output=True, text=True)
        self.assertNotIn("Traceback", result.stderr, "the verifier crashed")
        return result

    def assertRejected(self, episode, message):
        """One corrupted episode: exit 1, the summary, and `message` (a regex)
        among the problems, on a line naming the file and line 1."""
        path = self.write("bad.jsonl", [episode])
        result = self.verify(path, "-v")
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertEqual(result.stdout, "1 episodes, 0 successes verified, 1 failed\n")
        pattern = re.escape(path) + r":1 \(seed \d+, \w+\): .*" + message
        self.assertRegex(result.stderr, pattern)


class ValidDumps(VerifierCase):
    def test_each_outcome_passes(self):
        path = self.write("valid.jsonl", all_valid())
        result = self.verify(path)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "4 episodes, 1 successes verified, 0 failed\n")
        self.assertEqual(result.stderr, "")

    def test_gzip_dump_passes(self):
        path = self.write("valid.jsonl.gz", all_valid() * 3 + [""], compress=True)
        result = self.verify(path)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "12 episodes, 3 successes verified, 0 failed\n")

    def test_min_separation_may_be_absent_without_humans(self):
        episode = truncated_episode()
        del episode["metrics"]["min_separation"]
        result = self.verify(self.write("ok.jsonl", [episode]))
        self.assertEqual(result.returncode, 0, result.stderr)

    def test_a_respawn_moves_the_old_human_to_its_recorded_end(self):
        result = self.verify(self.write("respawn.jsonl", [respawn_episode()]))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "1 episodes, 1 successes verified, 0 failed\n")


def respawn_episode():
    """success_episode, but human 1 is replaced after step 3: it ended that
    step at (-1, 2), and its replacement stands at (1, 0) from row 4 on. Read
    as one motion, row 3 -> row 4 would run (-1, 2.25) -> (1, 0), 0.25 from
    the robot's centre half-way through step 3; the record says it did not."""
    episode = success_episode()
    for row in episode["crowd"]["human_positions"][4:]:
        row[2:4] = [1.0, 0.0]
    episode["crowd"]["human_respawns"] = [[4, 1, -1.0, 2.0]]
    return episode


class Corruptions(VerifierCase):
    def test_a_respawn_left_out_is_a_motion_through_the_robot(self):
        episode = respawn_episode()
        del episode["crowd"]["human_respawns"]
        self.assertRejected(episode, "success, but step 3 collides with human 1")

    def test_malformed_respawns(self):
        for entry, message in (([0, 1, 0.0, 0.0], r"human_respawns\[0\] names row 0"),
                               ([4, 2, 0.0, 0.0], r"and human 2; expected .* below 2"),
                               ([4, 1, 0.0], r"human_respawns\[0\] must be \[row, human, x, y\]"),
                               ([4.0, 1, 0.0, 0.0], r"must be \[row, human, x, y\]")):
            episode = respawn_episode()
            episode["crowd"]["human_respawns"] = [entry]
            self.assertRejected(episode, message)
        episode = respawn_episode()
        episode["crowd"]["human_respawns"] *= 2
        self.assertRejected(episode, "repeats row 4, human 1")
        episode = respawn_episode()
        episode["crowd"]["human_respawns"] = [[4, 1, -1.0, 2.0], [2, 0, 0.75, 1.0]]
        self.assertRejected(episode, "row 2, human 0 after row 4, human 1; entries must ascend")
        for value, message in ((True, r"human_respawns must be a list"),
                               ([[9, 1, 0.0, 0.0]], r"names row 9 .* in \[1, 7\]"),
                               ([[True, 1, 0.0, 0.0]], r"must be \[row, human, x, y\]")):
            episode = respawn_episode()
            episode["crowd"]["human_respawns"] = value
            self.assertRejected(episode, message)

    def test_a_replacement_inside_the_robot(self):
        episode = respawn_episode()
        for row in episode["crowd"]["human_positions"][4:]:
            row[2:4] = [0.2, 1.0]  # the robot is at (0, 1) in row 4
        self.assertRejected(episode, "human 1 is replaced at row 4 inside the robot")

    def test_human_on_the_path_of_a_success(self):
        episode = success_episode()
        for row in episode["crowd"]["human_positions"]:
            row[0] = 0.3  # human 0 at (0.3, 1): step 1 ends hypot(0.3, 0.5) < 0.6 from it
        self.assertRejected(episode, "success, but step 1 collides with human 0")

    def test_human_crossing_between_poses(self):
        # Human 1 runs across y = 0.875 during step 3 (robot y 0.75 -> 1): 1 m
        # away at both ends of the step, on the robot's centre half-way.
        episode = success_episode()
        rows = episode["crowd"]["human_positions"]
        rows[3][2:4] = [1.0, 0.875]
        rows[4][2:4] = [-1.0, 0.875]
        self.assertRejected(episode, "success, but step 3 collides with human 1")

    def test_pose_moved_into_a_human(self):
        episode = success_episode()
        episode["crowd"]["robot_poses"][4] = [0.6, 1.0, 0.0]
        self.assertRejected(episode, r"step 3: pose \[0\.6, 1\.0\] is not pose")
        self.assertRejected(episode, "collides with human 0")

    def test_over_speed(self):
        episode = success_episode()
        episode["crowd"]["robot"]["preferred_speed"] = 0.9
        self.assertRejected(episode, "step 0: speed 1 exceeds preferred_speed 0.9")

    def test_teleport(self):
        episode = human_collision_episode()
        for pose in episode["crowd"]["robot_poses"][2:]:
            pose[0] += 1.0
        self.assertRejected(episode, r"step 1: pose \[1\.0, 0\.5\] is not pose \[0\.0, 0\.25\]")

    def test_success_short_of_the_goal(self):
        episode = success_episode()
        c = episode["crowd"]
        for key in ("robot_poses", "robot_velocities", "human_positions"):
            c[key].pop()
        self.assertRejected(episode, "success, but the last pose .* is 0.5 from the goal")

    def test_goal_reached_before_the_end(self):
        episode = truncated_episode()
        episode["crowd"]["robot"]["goal"] = [0.1, 0.1]
        episode["metrics"]["time_ratio"] = 1.0 / math.hypot(0.1, 0.1)
        self.assertRejected(episode, "the goal is reached at pose 1")

    def test_collision_claimed_without_contact(self):
        episode = human_collision_episode()
        for row in episode["crowd"]["human_positions"]:
            row[1] = 1.7  # 0.7 from the last pose
        self.assertRejected(episode, "collision with human 0 claimed, but the last step keeps")

    def test_collision_names_the_wrong_wall(self):
        episode = wall_collision_episode()
        episode["crowd"]["collision"]["index"] = 0
        self.assertRejected(episode, "collision with wall 0 claimed")

    def test_collision_after_an_earlier_one(self):
        episode = human_collision_episode()
        for row in episode["crowd"]["human_positions"]:
            row[1] = 1.2  # step 2 already ends 0.45 from it
        self.assertRejected(episode, "step 2 collides with human 0, before the end")

    def test_unicycle_turns_too_far(self):
        episode = truncated_episode()
        episode["crowd"]["robot"]["max_rotation"] = 0.4
        self.assertRejected(episode, "step 0: turns 0.5 rad, more than max_rotation 0.4")

    def test_unicycle_moves_sideways(self):
        episode = wall_collision_episode()
        episode["crowd"]["robot_poses"][2][2] = 0.3  # heading 0.3 rad, moving along x
        self.assertRejected(episode, "step 1: velocity .* is not along the heading 0.3")

    def test_truncated_before_the_time_limit(self):
        episode = truncated_episode()
        episode["crowd"]["time_limit"] = 2.0
        self.assertRejected(episode, "truncated after 1 s, before the time limit 2 s")

    def test_run_past_the_time_limit(self):
        episode = success_episode()
        episode["crowd"]["time_limit"] = 1.0
        self.assertRejected(episode, "7 steps of 0.25 s run past the time limit 1 s")

    def test_each_wrong_metric(self):
        for key in ("navigation_time", "path_length", "min_separation", "discomfort_rate",
                    "time_ratio", "collision_human", "collision_wall"):
            with self.subTest(metric=key):
                episode = success_episode()
                episode["metrics"][key] += 0.01
                self.assertRejected(episode, "metrics.%s .*, but the trajectory gives" % key)
        episode = success_episode()
        episode["path_length"] = 2.0
        self.assertRejected(episode, "top-level path_length 2, but the trajectory gives 1.75")

    def test_metric_just_within_tolerance_passes(self):
        episode = success_episode()
        episode["metrics"]["time_ratio"] *= 1 + 5e-7
        self.assertEqual(self.verify(self.write("ok.jsonl", [episode])).returncode, 0)

    def test_missing_keys(self):
        episode = success_episode()
        del episode["crowd"]["robot_velocities"]
        self.assertRejected(episode, "malformed episode: missing key 'robot_velocities'")
        episode = success_episode()
        del episode["metrics"]["min_separation"]
        self.assertRejected(episode, "malformed episode: missing key 'min_separation'")

    def test_malformed_values(self):
        episode = success_episode()
        episode["crowd"]["human_positions"][2].pop()
        self.assertRejected(episode, r"human_positions\[2\] must be a list of 4 numbers")
        episode = success_episode()
        episode["crowd"]["robot"]["kinematics"] = "diff_drive"
        self.assertRejected(episode, "kinematics must be holonomic or unicycle")
        episode = success_episode()
        episode["crowd"]["dt"] = float("nan")  # json.dumps writes NaN
        self.assertRejected(episode, "crowd.dt must be a finite number")

    def test_one_bad_episode_among_good_ones_names_its_line(self):
        bad = success_episode()
        bad["metrics"]["navigation_time"] = 3.0
        path = self.write("mixed.jsonl", all_valid() + [bad] + all_valid())
        result = self.verify(path)
        self.assertEqual(result.returncode, 1)
        self.assertEqual(result.stdout, "9 episodes, 2 successes verified, 1 failed\n")
        self.assertEqual(result.stderr.count("\n"), 1, result.stderr)
        self.assertIn(path + ":5 (seed 11, success): metrics.navigation_time 3", result.stderr)


class UnusableInput(VerifierCase):
    def assertUnusable(self, path, message):
        result = self.verify(path)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertRegex(result.stderr, re.escape("verify_crowd_episodes: " + path) + message)

    def test_missing_file(self):
        self.assertUnusable(os.path.join(self.tmp.name, "absent.jsonl"), ": .*No such file")
        self.assertUnusable(os.path.join(self.tmp.name, "absent.jsonl.gz"), ": .*No such file")

    def test_line_that_is_not_json(self):
        path = self.write("broken.jsonl", [success_episode(), '{"seed": 2, "outcome": '])
        self.assertUnusable(path, ":2: not JSON")

    def test_truncated_gzip(self):
        path = self.write("cut.jsonl.gz", all_valid() * 20, compress=True)
        with open(path, "rb") as f:
            data = f.read()
        with open(path, "wb") as f:
            f.write(data[:len(data) // 2])
        self.assertUnusable(path, r":\d+: cannot read: ")

    def test_plain_text_named_gz(self):
        path = self.write("plain.jsonl", all_valid())
        os.rename(path, path + ".gz")
        self.assertUnusable(path + ".gz", ":1: cannot read: .*gzip")


if __name__ == "__main__":
    unittest.main()
