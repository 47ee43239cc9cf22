#!/usr/bin/env python3
"""Exact optimum of the paper's reward on an empty map (no learning involved).

Value iteration over the true state (x, y, heading) of the 21x21 grid world for
one goal, with the eq. 8 reward (docs/paper-mapping.md §3) and an optional path-length cost.
Then the greedy policy of that exact Q* is rolled out from every start at least
5 cells away, heading toward the goal, and compared with the motion-model
optimum (Dijkstra, Euclidean step lengths) -- in Euclidean length and in steps.

This answers: is a path-ratio shortfall the learner's fault or the reward's?
Standard library only. Usage:
  eq8_optimum.py [--r-target 30] [--r-obstacle -10] [--mu 0.1] [--eta 100]
                 [--gamma 0.95] [--length-cost 0] [--goals 10,10 0,10 ...]
"""
import argparse
import heapq
import math

W = H = 21
DX = [1, 1, 0, -1, -1, -1, 0, 1]
DY = [0, 1, 1, 1, 0, -1, -1, -1]


def occupied(x, y):
    return not (0 <= x < W and 0 <= y < H)


def sector(bearing_deg):
    if 110 <= bearing_deg <= 160:
        return 0
    if 70 <= bearing_deg < 110:
        return 1
    if 20 <= bearing_deg < 70:
        return 2
    return -1


SAMPLES = {}
for h in range(8):
    samples = []
    for dy in range(-3, 4):
        for dx in range(-3, 4):
            if dx == 0 and dy == 0:
                continue
            rel = math.remainder(math.atan2(dy, dx) - h * math.pi / 4, 2 * math.pi)
            s = sector(90 + math.degrees(rel))
            if s >= 0:
                samples.append((max(abs(dx), abs(dy)), dx, dy, s))
    SAMPLES[h] = sorted(samples)


def nearest_obstacle(x, y, h):
    d = [0, 0, 0]
    for steps, dx, dy, s in SAMPLES[h]:
        if d[s] == 0 and occupied(x + dx, y + dy):
            d[s] = steps
    return min([v for v in d if v > 0], default=4)  # "none" counts as range + 1


def optimum(goal, start, unit_steps):
    dist = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, s = heapq.heappop(queue)
        if d > dist[s]:
            continue
        if s[:2] == goal:
            return d
        x, y, h = s
        for a in range(3):
            nh = (h + 1 - a) % 8
            nx, ny = x + DX[nh], y + DY[nh]
            if occupied(nx, ny):
                continue
            nd = d + (1.0 if unit_steps else math.hypot(DX[nh], DY[nh]))
            n = (nx, ny, nh)
            if nd < dist.get(n, math.inf):
                dist[n] = nd
                heapq.heappush(queue, (nd, n))
    return math.inf


def solve(goal, args):
    gx, gy = goal
    states = [(x, y, h) for x in range(W) for y in range(H) for h in range(8)]
    d_obs = {s: nearest_obstacle(*s) for s in states}

    def transition(s, a):
        x, y, h = s
        nh = (h + 1 - a) % 8
        nx, ny = x + DX[nh], y + DY[nh]
        length = math.hypot(DX[nh], DY[nh])
        if occupied(nx, ny):
            return None, args.r_obstacle, True
        if (nx, ny) == goal:
            return None, args.r_target - args.length_cost * length, True
        d_before, d_now = math.hypot(x - gx, y - gy), math.hypot(nx - gx, ny - gy)
        r = (d_before - d_now) / (args.mu * d_now) + (d_obs[(nx, ny, nh)] - d_obs[s]) / args.eta
        return (nx, ny, nh), r - args.length_cost * length, False

    table = {(s, a): transition(s, a) for s in states for a in range(3)}
    value = {s: 0.0 for s in states}

    def q(s):
        return [r + (0.0 if done else args.gamma * value[n])
                for n, r, done in (table[(s, a)] for a in range(3))]

    for _ in range(5000):
        delta = 0.0
        for s in states:
            if s[:2] == goal:
                continue
            best = max(q(s))
            delta = max(delta, abs(best - value[s]))
            value[s] = best
        if delta < 1e-10:
            break

    successes = total = 0
    ratios, step_ratios = [], []
    for x in range(W):
        for y in range(H):
            if math.hypot(x - gx, y - gy) < 5:
                continue
            h = round(math.atan2(gy - y, gx - x) / (math.pi / 4)) % 8
            s, start, seen, length, steps = (x, y, h), (x, y, h), set(), 0.0, 0
            outcome = None
            while outcome is None:
                if s in seen:
                    outcome = "deadlock"
                    break
                seen.add(s)
                qs = q(s)
                a = qs.index(max(qs))
                n, r, done = table[(s, a)]
                nh = (s[2] + 1 - a) % 8
                length += math.hypot(DX[nh], DY[nh])
                steps += 1
                if done:
                    outcome = "success" if n is None and not occupied(s[0] + DX[nh], s[1] + DY[nh]) else "collision"
                s = n
            total += 1
            if outcome == "success":
                successes += 1
                ratios.append(length / optimum(goal, start, False))
                step_ratios.append(steps / optimum(goal, start, True))
    return (successes / total, sum(ratios) / max(1, len(ratios)),
            sum(step_ratios) / max(1, len(step_ratios)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--r-target", type=float, default=30.0)
    p.add_argument("--r-obstacle", type=float, default=-10.0)
    p.add_argument("--mu", type=float, default=0.1)
    p.add_argument("--eta", type=float, default=100.0)
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--length-cost", type=float, default=0.0)
    p.add_argument("--goals", nargs="+", default=["10,10", "0,10", "0,0", "3,7", "20,5", "1,1"])
    args = p.parse_args()
    print("goal     success  length_ratio  steps_ratio")
    for g in args.goals:
        goal = tuple(int(v) for v in g.split(","))
        success, ratio, step_ratio = solve(goal, args)
        print(f"{g:8} {success:7.3f}  {ratio:12.3f}  {step_ratio:11.3f}")


if __name__ == "__main__":
    main()
