#!/usr/bin/env python3
"""Independent checker for crowd episode dumps (`qplan eval --dump-episodes`
of the crowd_env environment; the format is docs/crowd.md, "Episode dumps,
the verifier and pictures").

Reads a JSON-lines dump (one episode per line, gzip when the name ends in
.gz) and replays every episode from its "crowd" record with the standard
library only, without any qplan code. The geometry, written here from the
format's definition alone:

  * within step i everything moves linearly: the robot from robot_poses[i]
    to robot_poses[i+1] (x, y), human h from its position in row i of
    human_positions to row i+1; a human replaced after step i (an entry
    [i+1, h, x, y] of the optional "human_respawns") moves to (x, y) in
    step i instead, and row i+1 holds its replacement's start;
  * the robot collides with human h in step i when the closest approach of
    the two moving centres over the step (the point of the relative motion
    segment nearest the origin, exactly) is < robot radius + human radius;
    its separation is that approach minus both radii;
  * the robot collides with wall j (an axis-aligned box [xmin, ymin, xmax,
    ymax]) in step i when the distance from its segment to the box is < the
    robot radius (0 when the segment meets the box).

Checks, per episode:
  * shape: every key of the format is present with the right type, numbers
    are finite, robot_poses and human_positions have steps + 1 rows (steps =
    the rows of robot_velocities), a row of human_positions 2 numbers per
    human, radii >= 0, dt, time_limit and preferred_speed > 0, known
    kinematics and human models, human_respawns entries [row, human, x, y]
    with integer row in [1, steps] and human in range, ascending by (row,
    human), none twice; a malformed episode is a failed one;
  * a replacement human starts clear of the robot's pose in its row;
  * kinematics, every step: robot_poses[i+1].xy == robot_poses[i].xy +
    v[i]*dt (1e-9 relative) and |v[i]| <= preferred_speed (1e-9 relative);
    unicycle also |wrap(yaw[i+1] - yaw[i])| <= max_rotation (+1e-9) and v[i]
    points along yaw[i+1] (no sideways part, no backwards part);
  * no episode runs past its time limit: (steps - 1) * dt < time_limit - 1e-9
    (the step that reaches the limit is the last);
  * "success": at least one step, the last pose is strictly within
    goal_tolerance of the goal, no step collides with a human or a wall,
    steps * dt <= time_limit, no pose before the last (from pose 1) reaches
    the goal, and "collision" is null;
  * "collision": at least one step, "collision" names a human or wall
    (`with`, `index`) that the last step does collide with, no earlier step
    collides with anything, and no pose before the last reaches the goal;
    (a claimed contact is accepted up to 1e-9 m of rounding, the env's own
    arithmetic; a claimed absence of contact is checked exactly);
  * "truncated": no step collides, no pose reaches the goal, steps * dt >=
    time_limit - 1e-9, and "collision" is null;
  * metrics (1e-6 relative): navigation_time = steps * dt; path_length (in
    metrics and at the top level) = the sum of the robot's segment lengths;
    min_separation = the smallest separation over steps and humans (absent or
    null without humans); discomfort_rate = the share of steps whose smallest
    separation is < discomfort_distance; time_ratio = navigation_time /
    (|goal - start| / preferred_speed); collision_human and collision_wall
    are 1 when the episode ended in that collision, else 0.

Prints "N episodes, S successes verified, F failed" (each failed episode's
first problem, or all with -v, on stderr as FILE:LINE (seed, outcome):
problem) and exits 1 when any episode fails a check, 2 on unusable input:
an unreadable file, a corrupt gzip stream, a line that is not JSON; the
message names the file and line.
"""

import argparse
import gzip
import json
import math
import sys
import zlib

OUTCOMES = ("success", "collision", "truncated")
KINEMATICS = ("holonomic", "unicycle")
HUMAN_MODELS = ("orca", "social_force", "linear")
MOTION_TOL = 1e-9   # relative: poses against velocities, speeds, rotations
METRIC_TOL = 1e-6   # relative: metrics against the trajectory
CONTACT_TOL = 1e-9  # metres: rounding allowed on a claimed contact
TIME_TOL = 1e-9     # seconds: the time-limit comparisons


# ---- reading --------------------------------------------------------------

def number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError("%s must be a finite number, got %r" % (what, value))
    return float(value)


def numbers(value, count, what):
    if not isinstance(value, list) or len(value) != count:
        raise ValueError("%s must be a list of %d numbers, got %r" % (what, count, value))
    return [number(v, "%s[%d]" % (what, k)) for k, v in enumerate(value)]


def rows(value, count, width, what):
    if not isinstance(value, list) or len(value) != count:
        raise ValueError("%s must have %d rows, has %s"
                         % (what, count, len(value) if isinstance(value, list) else repr(value)))
    return [numbers(row, width, "%s[%d]" % (what, i)) for i, row in enumerate(value)]


def positive(value, what, allow_zero=False):
    x = number(value, what)
    if x < 0 or (x == 0 and not allow_zero):
        raise ValueError("%s must be %s, got %r" % (what, ">= 0" if allow_zero else "> 0", value))
    return x


class Crowd:
    """The "crowd" record of one episode, validated (ValueError, KeyError)."""

    def __init__(self, c):
        if not isinstance(c, dict):
            raise ValueError("crowd must be an object")
        if not isinstance(c["scenario"], str):
            raise ValueError("crowd.scenario must be a string")
        self.dt = positive(c["dt"], "crowd.dt")
        self.time_limit = positive(c["time_limit"], "crowd.time_limit")
        self.discomfort = positive(c["discomfort_distance"], "crowd.discomfort_distance", True)
        r = c["robot"]
        if not isinstance(r, dict):
            raise ValueError("crowd.robot must be an object")
        self.radius = positive(r["radius"], "crowd.robot.radius", True)
        self.speed = positive(r["preferred_speed"], "crowd.robot.preferred_speed")
        self.kinematics = r["kinematics"]
        if self.kinematics not in KINEMATICS:
            raise ValueError("crowd.robot.kinematics must be holonomic or unicycle, got %r"
                             % (self.kinematics,))
        if self.kinematics == "unicycle":
            self.max_rotation = positive(r["max_rotation"], "crowd.robot.max_rotation", True)
        self.goal = numbers(r["goal"], 2, "crowd.robot.goal")
        self.goal_tolerance = positive(r["goal_tolerance"], "crowd.robot.goal_tolerance", True)
        if not isinstance(c["walls"], list):
            raise ValueError("crowd.walls must be a list")
        self.walls = [numbers(w, 4, "crowd.walls[%d]" % j) for j, w in enumerate(c["walls"])]
        for j, w in enumerate(self.walls):
            if w[0] > w[2] or w[1] > w[3]:
                raise ValueError("crowd.walls[%d] is not [xmin, ymin, xmax, ymax]: %r" % (j, w))
        if not isinstance(c["humans"], list):
            raise ValueError("crowd.humans must be a list")
        self.human_radii = []
        for h, human in enumerate(c["humans"]):
            if not isinstance(human, dict):
                raise ValueError("crowd.humans[%d] must be an object" % h)
            self.human_radii.append(positive(human["radius"], "crowd.humans[%d].radius" % h, True))
            if human["model"] not in HUMAN_MODELS:
                raise ValueError("crowd.humans[%d].model must be orca, social_force or linear, "
                                 "got %r" % (h, human["model"]))
        velocities = c["robot_velocities"]
        if not isinstance(velocities, list):
            raise ValueError("crowd.robot_velocities must be a list")
        self.steps = len(velocities)
        self.velocities = rows(velocities, self.steps, 2, "crowd.robot_velocities")
        self.poses = rows(c["robot_poses"], self.steps + 1, 3, "crowd.robot_poses")
        self.humans = rows(c["human_positions"], self.steps + 1, 2 * len(self.human_radii),
                           "crowd.human_positions")
        self.respawn_ends = {}  # (row, human) -> where the replaced human ended
        respawns = c.get("human_respawns", [])
        if not isinstance(respawns, list):
            raise ValueError("crowd.human_respawns must be a list")
        last = None  # the previous entry's (row, human)
        for j, entry in enumerate(respawns):
            what = "crowd.human_respawns[%d]" % j
            if (not isinstance(entry, list) or len(entry) != 4
                    or any(isinstance(v, bool) or not isinstance(v, int) for v in entry[:2])):
                raise ValueError("%s must be [row, human, x, y] with integer row and human, got %r"
                                 % (what, entry))
            row, human = entry[0], entry[1]
            if not 1 <= row <= self.steps or not 0 <= human < len(self.human_radii):
                raise ValueError("%s names row %d and human %d; expected a row in [1, %d] and a "
                                 "human below %d" % (what, row, human, self.steps,
                                                     len(self.human_radii)))
            if (row, human) in self.respawn_ends:
                raise ValueError("%s repeats row %d, human %d" % (what, row, human))
            if last is not None and (row, human) < last:
                raise ValueError("%s: row %d, human %d after row %d, human %d; entries must "
                                 "ascend by (row, human)" % ((what, row, human) + last))
            last = (row, human)
            self.respawn_ends[(row, human)] = numbers(entry[2:], 2, what + "[2:]")
        self.collision = c["collision"]
        if self.collision is not None:
            col = self.collision
            if (not isinstance(col, dict) or col.get("with") not in ("human", "wall")
                    or isinstance(col.get("index"), bool) or not isinstance(col.get("index"), int)):
                raise ValueError('crowd.collision must be null or {"with": "human" | "wall", '
                                 '"index": i}, got %r' % (col,))


# ---- geometry -------------------------------------------------------------

def closest_approach(p0, p1, q0, q1):
    """Smallest distance between two points moving linearly p0->p1, q0->q1
    over the same interval."""
    rx, ry = p0[0] - q0[0], p0[1] - q0[1]
    dx = (p1[0] - p0[0]) - (q1[0] - q0[0])
    dy = (p1[1] - p0[1]) - (q1[1] - q0[1])
    dd = dx * dx + dy * dy
    t = 0.0 if dd == 0.0 else min(1.0, max(0.0, -(rx * dx + ry * dy) / dd))
    return math.hypot(rx + t * dx, ry + t * dy)


def point_segment_distance(p, a, b):
    return closest_approach(a, b, p, p)


def point_box_distance(p, box):
    dx = max(box[0] - p[0], 0.0, p[0] - box[2])
    dy = max(box[1] - p[1], 0.0, p[1] - box[3])
    return math.hypot(dx, dy)


def segment_meets_box(a, b, box):
    """Liang-Barsky: whether segment a-b has a point in the closed box."""
    t0, t1 = 0.0, 1.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0] - box[0]), (dx, box[2] - a[0]),
                 (-dy, a[1] - box[1]), (dy, box[3] - a[1])):
        if p == 0.0:
            if q < 0.0:
                return False
        elif p < 0.0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
        if t0 > t1:
            return False
    return True


def segment_box_distance(a, b, box):
    if segment_meets_box(a, b, box):
        return 0.0
    # Apart, the nearest pair has an endpoint of the segment or a corner of the box.
    corners = ((box[0], box[1]), (box[2], box[1]), (box[0], box[3]), (box[2], box[3]))
    return min([point_box_distance(a, box), point_box_distance(b, box)]
               + [point_segment_distance(c, a, b) for c in corners])


def wrap(angle):
    return math.remainder(angle, 2.0 * math.pi)


def close(value, expected, tol):
    return abs(value - expected) <= tol * max(1.0, abs(expected))


# ---- checks ---------------------------------------------------------------

def kinematics_problems(c):
    problems = []
    limit = c.speed * (1.0 + MOTION_TOL)
    for i, v in enumerate(c.velocities):
        a, b = c.poses[i], c.poses[i + 1]
        for k in (0, 1):
            if not close(b[k], a[k] + v[k] * c.dt, MOTION_TOL):
                problems.append("step %d: pose %r is not pose %r + velocity %r * dt %g"
                                % (i, b[:2], a[:2], v, c.dt))
                break
        speed = math.hypot(v[0], v[1])
        if speed > limit:
            problems.append("step %d: speed %.9g exceeds preferred_speed %g" % (i, speed, c.speed))
        if c.kinematics == "unicycle":
            turn = wrap(b[2] - a[2])
            if abs(turn) > c.max_rotation + MOTION_TOL:
                problems.append("step %d: turns %.9g rad, more than max_rotation %g"
                                % (i, turn, c.max_rotation))
            hx, hy = math.cos(b[2]), math.sin(b[2])
            scale = MOTION_TOL * max(1.0, speed)
            if abs(v[0] * hy - v[1] * hx) > scale or v[0] * hx + v[1] * hy < -scale:
                problems.append("step %d: velocity %r is not along the heading %.9g"
                                % (i, v, b[2]))
    return problems


def step_contacts(c):
    """Per step: (separations over humans, distances to the walls)."""
    out = []
    for i in range(c.steps):
        p0, p1 = c.poses[i][:2], c.poses[i + 1][:2]
        seps = []
        for h, rh in enumerate(c.human_radii):
            q0 = c.humans[i][2 * h:2 * h + 2]
            q1 = c.respawn_ends.get((i + 1, h), c.humans[i + 1][2 * h:2 * h + 2])
            seps.append(closest_approach(p0, p1, q0, q1) - c.radius - rh)
        out.append((seps, [segment_box_distance(p0, p1, w) for w in c.walls]))
    return out


def first_contact(seps, walls, radius):
    """The first thing a step collides with, checked exactly: ("human", h),
    ("wall", j) or None."""
    for h, s in enumerate(seps):
        if s < 0.0:
            return ("human", h)
    for j, d in enumerate(walls):
        if d < radius:
            return ("wall", j)
    return None


def outcome_problems(c, outcome, contacts):
    problems = []
    if c.steps and (c.steps - 1) * c.dt >= c.time_limit - TIME_TOL:
        problems.append("%d steps of %g s run past the time limit %g s"
                        % (c.steps, c.dt, c.time_limit))
    gx, gy = c.goal
    reached = [k for k in range(1, c.steps + 1)
               if math.hypot(c.poses[k][0] - gx, c.poses[k][1] - gy) < c.goal_tolerance]
    hits = [(i, first_contact(s, w, c.radius)) for i, (s, w) in enumerate(contacts)]
    hits = [(i, what) for i, what in hits if what is not None]
    if outcome != "collision" and c.collision is not None:
        problems.append("%s, but crowd.collision is %r" % (outcome, c.collision))
    if outcome in ("success", "collision") and c.steps == 0:
        problems.append("%s without a single step" % outcome)
        return problems
    if outcome == "success":
        for i, (kind, index) in hits[:1]:
            problems.append("success, but step %d collides with %s %d" % (i, kind, index))
        if c.steps not in reached:
            last = c.poses[-1]
            problems.append("success, but the last pose (%.9g, %.9g) is %.9g from the goal "
                            "(tolerance %g)" % (last[0], last[1],
                                                math.hypot(last[0] - gx, last[1] - gy),
                                                c.goal_tolerance))
        if c.steps * c.dt > c.time_limit + TIME_TOL:
            problems.append("success after %g s, beyond the time limit %g s"
                            % (c.steps * c.dt, c.time_limit))
    elif outcome == "collision":
        last = c.steps - 1
        col = c.collision
        if col is None:
            problems.append("collision, but crowd.collision is null")
        else:
            seps, walls = contacts[last]
            kind, index = col["with"], col["index"]
            if kind == "human" and not 0 <= index < len(seps):
                problems.append("collision with human %d of %d" % (index, len(seps)))
            elif kind == "wall" and not 0 <= index < len(walls):
                problems.append("collision with wall %d of %d" % (index, len(walls)))
            elif kind == "human" and seps[index] >= CONTACT_TOL:
                problems.append("collision with human %d claimed, but the last step keeps "
                                "%.9g m from it" % (index, seps[index]))
            elif kind == "wall" and walls[index] - c.radius >= CONTACT_TOL:
                problems.append("collision with wall %d claimed, but the last step keeps "
                                "%.9g m from it" % (index, walls[index] - c.radius))
        earlier = [(i, what) for i, what in hits if i != last]
        for i, (kind, index) in earlier[:1]:
            problems.append("step %d collides with %s %d, before the end" % (i, kind, index))
    else:
        for i, (kind, index) in hits[:1]:
            problems.append("%s, but step %d collides with %s %d" % (outcome, i, kind, index))
        if c.steps * c.dt < c.time_limit - TIME_TOL:
            problems.append("truncated after %g s, before the time limit %g s"
                            % (c.steps * c.dt, c.time_limit))
    early = [k for k in reached if k < c.steps or outcome == "truncated"]
    if early:
        problems.append("the goal is reached at pose %d, yet the episode goes on or is %s"
                        % (early[0], outcome))
    return problems


def metric_problems(episode, c, outcome, contacts):
    metrics = episode["metrics"]
    if not isinstance(metrics, dict):
        raise ValueError("metrics must be an object")
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(c.poses, c.poses[1:]))
    navigation_time = c.steps * c.dt
    start = c.poses[0]
    straight = math.hypot(c.goal[0] - start[0], c.goal[1] - start[1])
    smallest = [min(seps) for seps, _ in contacts if seps]
    ended = c.collision["with"] if outcome == "collision" and c.collision else None
    expected = {
        "navigation_time": navigation_time,
        "path_length": length,
        "collision_human": 1.0 if ended == "human" else 0.0,
        "collision_wall": 1.0 if ended == "wall" else 0.0,
    }
    if c.steps:
        expected["discomfort_rate"] = sum(1 for s in smallest if s < c.discomfort) / c.steps
    if straight > 0.0:
        expected["time_ratio"] = navigation_time / (straight / c.speed)
    if smallest:
        expected["min_separation"] = min(smallest)
    problems = []
    claimed = {"top-level path_length": number(episode["path_length"], "path_length")}
    for key in expected:
        claimed[key] = number(metrics[key], "metrics." + key)
    if not smallest and metrics.get("min_separation") is not None:
        problems.append("metrics.min_separation %r, but no step has a human"
                        % (metrics["min_separation"],))
    expected["top-level path_length"] = length
    for key, value in claimed.items():
        if not close(value, expected[key], METRIC_TOL):
            problems.append("%s %.9g, but the trajectory gives %.9g"
                            % (key if key.startswith("top") else "metrics." + key,
                               value, expected[key]))
    return problems


def respawn_problems(c):
    """A replacement human starts clear of the robot: crowd_env places it at
    least both radii plus the discomfort distance from the robot (checked
    here without the discomfort distance)."""
    problems = []
    for (row, h), _ in sorted(c.respawn_ends.items()):
        x, y = c.humans[row][2 * h:2 * h + 2]
        gap = (math.hypot(x - c.poses[row][0], y - c.poses[row][1]) - c.radius
               - c.human_radii[h])
        if gap < 0.0:
            problems.append("human %d is replaced at row %d inside the robot (separation %.6g)"
                            % (h, row, gap))
    return problems


def check_episode(episode):
    """Returns a list of problems (empty when the episode is consistent).
    Raises KeyError, ValueError or TypeError on a malformed episode."""
    if not isinstance(episode, dict):
        raise ValueError("not a JSON object")
    if "seed" not in episode:  # required, only reported
        raise KeyError("seed")
    outcome = episode["outcome"]
    if outcome not in OUTCOMES:
        raise ValueError("outcome must be success, collision or truncated, got %r" % (outcome,))
    c = Crowd(episode["crowd"])
    contacts = step_contacts(c)
    return (kinematics_problems(c) + respawn_problems(c) + outcome_problems(c, outcome, contacts)
            + metric_problems(episode, c, outcome, contacts))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dump", help="JSON-lines crowd dump from qplan eval --dump-episodes "
                                     "(.gz accepted)")
    parser.add_argument("--verbose", "-v", action="store_true", help="list every problem")
    args = parser.parse_args(argv)

    opener = gzip.open if args.dump.endswith(".gz") else open
    try:
        f = opener(args.dump, "rt", encoding="utf-8")
    except OSError as e:
        print("verify_crowd_episodes: %s: cannot read: %s" % (args.dump, e), file=sys.stderr)
        return 2
    episodes = successes = failed = 0
    line_number = 0
    with f:
        while True:
            try:
                line = f.readline()
            except (OSError, EOFError, zlib.error, UnicodeDecodeError) as e:
                print("verify_crowd_episodes: %s:%d: cannot read: %s"
                      % (args.dump, line_number + 1, e), file=sys.stderr)
                return 2
            if not line:
                break
            line_number += 1
            if not line.strip():
                continue
            where = "%s:%d" % (args.dump, line_number)
            try:
                episode = json.loads(line)
            except json.JSONDecodeError as e:
                print("verify_crowd_episodes: %s: not JSON: %s" % (where, e), file=sys.stderr)
                return 2
            episodes += 1
            try:
                problems = check_episode(episode)
            except KeyError as e:
                problems = ["malformed episode: missing key %s" % e]
            except (TypeError, ValueError) as e:
                problems = ["malformed episode: %s" % e]
            if problems:
                failed += 1
                info = episode if isinstance(episode, dict) else {}
                for p in problems if args.verbose else problems[:1]:
                    print("%s (seed %s, %s): %s" % (where, info.get("seed", "?"),
                                                    info.get("outcome", "?"), p), file=sys.stderr)
            elif episode["outcome"] == "success":
                successes += 1
    print("%d episodes, %d successes verified, %d failed" % (episodes, successes, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
