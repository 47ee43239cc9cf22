#!/usr/bin/env python3
"""Independent checker for `qplan eval --dump-episodes` files.

Reads a JSON-lines dump (one episode per line) and, for every episode,
re-simulates the recorded actions from `start` on `map` under the motion model
of docs/paper-mapping.md §1, written here from that reading alone, without any
qplan code:

  * a pose is a cell (x, y) and a heading h in 0..7, meaning h*45 degrees
    counter-clockwise from +x; map row 0 is y = 0; '.' is free, '@' occupied,
    and every cell outside the map counts as occupied;
  * action 0 (a1) turns to h+1 and steps, action 1 (a2) steps along h,
    action 2 (a3) turns to h-1 and steps; a step moves one cell along the new
    heading (diagonals move (+-1, +-1));
  * with "action_set": "paper3_plus_spin" (absent means "paper3", the three
    actions above) also action 3, which turns to h+2 in place, and action 4,
    which turns to h-2 in place; a turn in place moves nothing, has length 0
    and never collides;
  * a step collides when its target cell is occupied; with corner_cutting
    "forbid" a diagonal step also collides when either orthogonal neighbour it
    passes ((x+dx, y) or (x, y+dy)) is occupied.

Checks, per episode:
  * every recorded pose equals the simulated one (poses[0] == start, and
    poses[i+1] is the pose the i-th action leads to, also for a colliding
    action, whose recorded pose is its target);
  * "success": the last pose is on the goal cell, no step collided, and the
    goal was not reached earlier (reaching it ends the episode);
  * "collision": the last action collides and no earlier one does;
  * any other outcome: no collision, and the goal is never reached;
    (whether a "deadlock" is a repeated pose or a dead end depends on action
    masks the dump does not describe, so it is not checked further);
  * path_length (when present) is the Euclidean length of the poses, and
    optimal_length (when present) is the motion-model optimum computed here by
    Dijkstra, never longer than a successful path.

Prints "N episodes, S successes verified, F failed" and exits 1 when any
episode fails a check (in particular when any claimed success is invalid),
2 on unusable input (unreadable file, a line that is not JSON).
"""

import argparse
import gzip
import heapq
import json
import math
import sys

HEADING_DX = (1, 1, 0, -1, -1, -1, 0, 1)
HEADING_DY = (0, 1, 1, 1, 0, -1, -1, -1)
OUTCOMES = ("success", "collision", "truncated", "deadlock")
EPS = 1e-6


class Grid:
    def __init__(self, rows):
        if not isinstance(rows, list) or not rows:
            raise ValueError("map must be a non-empty list of rows")
        width = len(rows[0])
        for y, row in enumerate(rows):
            if not isinstance(row, str) or len(row) != width:
                raise ValueError("map row %d is not a string of width %d" % (y, width))
            if set(row) - {".", "@"}:
                raise ValueError("map row %d has characters other than '.' and '@'" % y)
        self.rows = rows
        self.width = width
        self.height = len(rows)

    def occupied(self, x, y):
        if x < 0 or y < 0 or x >= self.width or y >= self.height:
            return True
        return self.rows[y][x] == "@"


ACTION_SETS = {"paper3": (0, 1, 2), "paper3_plus_spin": (0, 1, 2, 3, 4)}


def step(grid, pose, action, forbid):
    """Returns (next pose, collides) for one action from pose (x, y, h)."""
    x, y, h = pose
    if action in (3, 4):  # turn 90 degrees in place, left (3) or right (4)
        return (x, y, (h + (2 if action == 3 else -2)) % 8), False
    nh = (h + 1 - action) % 8
    dx, dy = HEADING_DX[nh], HEADING_DY[nh]
    nxt = (x + dx, y + dy, nh)
    collides = grid.occupied(nxt[0], nxt[1])
    if forbid and nh % 2 == 1:
        collides = collides or grid.occupied(x + dx, y) or grid.occupied(x, y + dy)
    return nxt, collides


def optimal_length(grid, start, goal, forbid, actions=(0, 1, 2)):
    """Dijkstra over (x, y, h), step cost = Euclidean step length (0 for a turn
    in place); None if unreachable."""
    dist = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, pose = heapq.heappop(queue)
        if d > dist.get(pose, math.inf):
            continue
        if (pose[0], pose[1]) == goal:
            return d
        for action in actions:
            nxt, collides = step(grid, pose, action, forbid)
            if collides:
                continue
            if action in (3, 4):
                nd = d
            else:
                nd = d + (math.sqrt(2.0) if nxt[2] % 2 == 1 else 1.0)
            if nd < dist.get(nxt, math.inf) - 1e-12:
                dist[nxt] = nd
                heapq.heappush(queue, (nd, nxt))
    return None


def as_pose(value, what):
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise ValueError("%s must be [x, y, heading], got %r" % (what, value))
    if not 0 <= value[2] < 8:
        raise ValueError("%s heading %d is not in 0..7" % (what, value[2]))
    return tuple(value)


def check_episode(episode, check_optimal=True):
    """Returns a list of problems (empty when the episode is consistent)."""
    problems = []
    grid = Grid(episode["map"])
    rule = episode.get("corner_cutting", "allow")
    if rule not in ("allow", "forbid"):
        raise ValueError("corner_cutting must be allow or forbid, got %r" % (rule,))
    forbid = rule == "forbid"
    action_set = episode.get("action_set", "paper3")
    if action_set not in ACTION_SETS:
        raise ValueError("action_set must be paper3 or paper3_plus_spin, got %r" % (action_set,))
    allowed_actions = ACTION_SETS[action_set]
    start = as_pose(episode["start"], "start")
    goal = episode["goal"]
    if not isinstance(goal, list) or len(goal) != 2:
        raise ValueError("goal must be [x, y], got %r" % (goal,))
    goal = tuple(goal)
    actions = episode["actions"]
    poses = [as_pose(p, "poses[%d]" % i) for i, p in enumerate(episode["poses"])]
    outcome = episode["outcome"]
    if outcome not in OUTCOMES:
        problems.append("unknown outcome %r" % (outcome,))
        return problems
    if any(a not in allowed_actions or isinstance(a, bool) for a in actions):
        problems.append("actions must be %s" % ", ".join(str(a) for a in allowed_actions))
        return problems
    if len(poses) != len(actions) + 1:
        problems.append("%d poses for %d actions (expected actions + 1)" % (len(poses), len(actions)))
    if not poses or poses[0] != start:
        problems.append("poses[0] %s is not the start %s" % (poses[0] if poses else None, start))
    if grid.occupied(start[0], start[1]):
        problems.append("start %s is on an obstacle" % (start,))
    if grid.occupied(goal[0], goal[1]):
        problems.append("goal %s is on an obstacle" % (goal,))

    pose = start
    simulated = [start]
    collisions = []  # indices of colliding actions
    goal_reached_at = []  # indices of actions that end on the goal without colliding
    for i, action in enumerate(actions):
        pose, collides = step(grid, pose, action, forbid)
        simulated.append(pose)
        if collides:
            collisions.append(i)
        elif (pose[0], pose[1]) == goal:
            goal_reached_at.append(i)
        if i + 1 < len(poses) and poses[i + 1] != pose:
            problems.append("step %d (action %d): recorded pose %s, the motion model gives %s"
                            % (i, action, poses[i + 1], pose))
            break
    last = len(actions) - 1

    if outcome == "success":
        if not actions:
            problems.append("success without a single action")
        if collisions:
            problems.append("success, but action %d collides" % collisions[0])
        end = simulated[-1]
        if (end[0], end[1]) != goal:
            problems.append("success, but the path ends at %s, not on the goal %s"
                            % ((end[0], end[1]), goal))
        if poses and (poses[-1][0], poses[-1][1]) != goal:
            problems.append("success, but the last recorded pose %s is not on the goal %s"
                            % (poses[-1], goal))
        if goal_reached_at and goal_reached_at[0] != last:
            problems.append("the goal is reached at step %d, before the end" % goal_reached_at[0])
    elif outcome == "collision":
        if not actions:
            problems.append("collision without a single action")
        elif last not in collisions:
            problems.append("collision claimed, but the last action (%d) does not collide" % last)
        if any(c != last for c in collisions):
            problems.append("an action after the collision at step %d"
                            % min(c for c in collisions if c != last))
        if goal_reached_at:
            problems.append("the goal is reached at step %d, yet the outcome is collision"
                            % goal_reached_at[0])
    else:
        if collisions:
            problems.append("%s, but action %d collides" % (outcome, collisions[0]))
        if goal_reached_at:
            problems.append("the goal is reached at step %d, yet the outcome is %s"
                            % (goal_reached_at[0], outcome))

    if "path_length" in episode and len(poses) == len(actions) + 1:
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
        if abs(length - float(episode["path_length"])) > EPS * max(1.0, length):
            problems.append("path_length %s, but the poses measure %.9g"
                            % (episode["path_length"], length))
    if check_optimal:
        optimum = optimal_length(grid, start, goal, forbid, allowed_actions)
        if "optimal_length" in episode:
            claimed = float(episode["optimal_length"])
            if optimum is None:
                problems.append("optimal_length %s, but the goal is unreachable" % claimed)
            elif abs(claimed - optimum) > EPS * max(1.0, optimum):
                problems.append("optimal_length %.9g, but Dijkstra gives %.9g" % (claimed, optimum))
        if outcome == "success" and not problems and optimum is not None:
            length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
            if length < optimum - EPS:
                problems.append("a path of length %.9g beats the optimum %.9g" % (length, optimum))
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dump", help="JSON-lines file from qplan eval --dump-episodes (.gz accepted)")
    parser.add_argument("--no-optimal", action="store_true",
                        help="skip re-computing optimal_length (faster on big maps)")
    parser.add_argument("--verbose", "-v", action="store_true", help="list every problem")
    args = parser.parse_args(argv)

    try:
        opener = gzip.open if args.dump.endswith(".gz") else open
        with opener(args.dump, "rt", encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        print("verify_episodes: cannot read %s: %s" % (args.dump, e), file=sys.stderr)
        return 2

    episodes = successes = failed = 0
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        where = "%s:%d" % (args.dump, number)
        try:
            episode = json.loads(line)
        except json.JSONDecodeError as e:
            print("verify_episodes: %s: not JSON: %s" % (where, e), file=sys.stderr)
            return 2
        episodes += 1
        try:
            if not isinstance(episode, dict):
                raise ValueError("not a JSON object")
            problems = check_episode(episode, not args.no_optimal)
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
        elif episode.get("outcome") == "success":
            successes += 1
    print("%d episodes, %d successes verified, %d failed" % (episodes, successes, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
