// The motion model and the motion-model optimum (docs/paper-mapping.md §1, §13).
// Expected values are worked out by hand in the comments; two independent
// oracles (exhaustive enumeration and Bellman-Ford relaxation) cross-check
// the Dijkstra search on maps too large to solve by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan::grid {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// ---------------------------------------------------------------------------
// kinematicStep / headingAfter
// ---------------------------------------------------------------------------

struct StepCase {
  int heading;
  int action;
  int dx;
  int dy;
  int new_heading;
};

// Written out by hand from "h*45° CCW from +x, y up": a1 turns 45° left (h+1),
// a2 keeps h, a3 turns 45° right (h-1), and the step goes along the new heading.
const StepCase kStepTable[] = {
    // h0 east: a1 -> NE, a2 -> E, a3 -> SE
    {0, 0, 1, 1, 1},
    {0, 1, 1, 0, 0},
    {0, 2, 1, -1, 7},
    // h1 north-east: a1 -> N, a2 -> NE, a3 -> E
    {1, 0, 0, 1, 2},
    {1, 1, 1, 1, 1},
    {1, 2, 1, 0, 0},
    // h2 north: a1 -> NW, a2 -> N, a3 -> NE
    {2, 0, -1, 1, 3},
    {2, 1, 0, 1, 2},
    {2, 2, 1, 1, 1},
    // h3 north-west: a1 -> W, a2 -> NW, a3 -> N
    {3, 0, -1, 0, 4},
    {3, 1, -1, 1, 3},
    {3, 2, 0, 1, 2},
    // h4 west: a1 -> SW, a2 -> W, a3 -> NW
    {4, 0, -1, -1, 5},
    {4, 1, -1, 0, 4},
    {4, 2, -1, 1, 3},
    // h5 south-west: a1 -> S, a2 -> SW, a3 -> W
    {5, 0, 0, -1, 6},
    {5, 1, -1, -1, 5},
    {5, 2, -1, 0, 4},
    // h6 south: a1 -> SE, a2 -> S, a3 -> SW
    {6, 0, 1, -1, 7},
    {6, 1, 0, -1, 6},
    {6, 2, -1, -1, 5},
    // h7 south-east: a1 -> E (wraps to 0), a2 -> SE, a3 -> S
    {7, 0, 1, 0, 0},
    {7, 1, 1, -1, 7},
    {7, 2, 0, -1, 6},
};

TEST(Motion, KinematicStepAllHeadingsAndActions) {
  ASSERT_EQ(sizeof(kStepTable) / sizeof(kStepTable[0]), 24u);
  for (const auto& c : kStepTable) {
    SCOPED_TRACE(::testing::Message() << "heading " << c.heading << " action " << c.action);
    EXPECT_EQ(headingAfter(c.heading, c.action), c.new_heading);
    const GridPose next = kinematicStep({10, 20, c.heading}, c.action);
    EXPECT_EQ(next.x, 10 + c.dx);
    EXPECT_EQ(next.y, 20 + c.dy);
    EXPECT_EQ(next.heading, c.new_heading);
    // Cross-check against the geometry: the step is the unit vector of the
    // new heading's angle, rounded to the lattice.
    const double angle = c.new_heading * M_PI / 4.0;
    EXPECT_EQ(c.dx, static_cast<int>(std::lround(std::cos(angle) * kSqrt2 * 0.99)));
    EXPECT_EQ(c.dy, static_cast<int>(std::lround(std::sin(angle) * kSqrt2 * 0.99)));
  }
}

TEST(Motion, HeadingHelpers) {
  EXPECT_EQ(wrapHeading(8), 0);
  EXPECT_EQ(wrapHeading(-1), 7);
  EXPECT_EQ(wrapHeading(-9), 7);
  EXPECT_EQ(wrapHeading(17), 1);
  for (int h = 0; h < kHeadings; ++h) {
    EXPECT_EQ(isDiagonal(h), h % 2 == 1) << h;
    EXPECT_DOUBLE_EQ(stepLength(h), h % 2 == 1 ? kSqrt2 : 1.0) << h;
  }
}

// ---------------------------------------------------------------------------
// stepCollides
// ---------------------------------------------------------------------------

TEST(Motion, StepCollidesAtEveryBorder) {
  const GridMap map(5, 4);
  for (CornerCutting rule : {CornerCutting::Allow, CornerCutting::Forbid}) {
    SCOPED_TRACE(toString(rule));
    // West border: from (0, 2) facing west, a2 goes to (-1, 2).
    EXPECT_TRUE(stepCollides(map, {0, 2, 4}, 1, rule));
    // East border: from (4, 2) facing east, a2 goes to (5, 2).
    EXPECT_TRUE(stepCollides(map, {4, 2, 0}, 1, rule));
    // North border: from (2, 3) facing north, a2 goes to (2, 4); height is 4.
    EXPECT_TRUE(stepCollides(map, {2, 3, 2}, 1, rule));
    // South border: from (2, 0) facing east, a3 turns to SE and goes to (3, -1).
    EXPECT_TRUE(stepCollides(map, {2, 0, 0}, 2, rule));
    // ... but a1 from there goes NE to (3, 1), inside.
    EXPECT_FALSE(stepCollides(map, {2, 0, 0}, 0, rule));
    // Corner (0, 0) facing SW: every action leaves the map
    // (a1 -> (0,-1), a2 -> (-1,-1), a3 -> (-1,0)).
    for (int a = 0; a < kActions; ++a) EXPECT_TRUE(stepCollides(map, {0, 0, 5}, a, rule)) << a;
    // Interior cell: nothing collides in an empty map.
    for (int h = 0; h < kHeadings; ++h)
      for (int a = 0; a < kActions; ++a) EXPECT_FALSE(stepCollides(map, {2, 2, h}, a, rule));
  }
}

TEST(Motion, StepCollidesWithObstacles) {
  GridMap map(5, 5);
  map.setOccupied(3, 2, true);
  for (CornerCutting rule : {CornerCutting::Allow, CornerCutting::Forbid}) {
    SCOPED_TRACE(toString(rule));
    // (2,2) facing east: a2 targets (3,2), the obstacle.
    EXPECT_TRUE(stepCollides(map, {2, 2, 0}, 1, rule));
    // (3,3) facing south: a2 targets (3,2).
    EXPECT_TRUE(stepCollides(map, {3, 3, 6}, 1, rule));
    // (4,3) facing west: a1 turns to SW and targets (3,2).
    EXPECT_TRUE(stepCollides(map, {4, 3, 4}, 0, rule));
    // (2,2) facing west: a2 targets (1,2), free.
    EXPECT_FALSE(stepCollides(map, {2, 2, 4}, 1, rule));
  }
}

TEST(Motion, CornerCuttingAllowChecksOnlyTheTarget) {
  // Robot at (2,2) facing east; a1 turns to NE and targets (3,3). The two
  // orthogonal cells it passes are (3,2) (ahead) and (2,3) (directly left).
  const GridPose pose{2, 2, 0};
  for (GridCell blocked : {GridCell{3, 2}, GridCell{2, 3}}) {
    GridMap map(5, 5);
    map.setOccupied(blocked.x, blocked.y, true);
    SCOPED_TRACE(::testing::Message() << "blocked (" << blocked.x << "," << blocked.y << ")");
    EXPECT_FALSE(stepCollides(map, pose, 0, CornerCutting::Allow));  // miss: only target checked
    EXPECT_TRUE(stepCollides(map, pose, 0, CornerCutting::Forbid));  // hit: orthogonal cell
  }
  // Target itself occupied: both rules collide.
  GridMap target(5, 5);
  target.setOccupied(3, 3, true);
  EXPECT_TRUE(stepCollides(target, pose, 0, CornerCutting::Allow));
  EXPECT_TRUE(stepCollides(target, pose, 0, CornerCutting::Forbid));
  // An obstacle that is neither target nor orthogonal cell (1,1): neither collides.
  GridMap elsewhere(5, 5);
  elsewhere.setOccupied(1, 1, true);
  EXPECT_FALSE(stepCollides(elsewhere, pose, 0, CornerCutting::Allow));
  EXPECT_FALSE(stepCollides(elsewhere, pose, 0, CornerCutting::Forbid));
}

TEST(Motion, CornerCuttingForbidOnDiagonalHeading) {
  // Robot at (2,2) facing NE, a2 targets (3,3) and passes (3,2) and (2,3).
  GridMap map(5, 5);
  map.setOccupied(2, 3, true);
  EXPECT_FALSE(stepCollides(map, {2, 2, 1}, 1, CornerCutting::Allow));
  EXPECT_TRUE(stepCollides(map, {2, 2, 1}, 1, CornerCutting::Forbid));
  // An axis step (a1 from NE turns to N, target (2,3)) collides under both.
  EXPECT_TRUE(stepCollides(map, {2, 2, 1}, 0, CornerCutting::Allow));
  // a3 from NE turns to E, target (3,2): free, and an axis step has no
  // orthogonal cells, so Forbid agrees.
  EXPECT_FALSE(stepCollides(map, {2, 2, 1}, 2, CornerCutting::Allow));
  EXPECT_FALSE(stepCollides(map, {2, 2, 1}, 2, CornerCutting::Forbid));
  // South-west diagonal from (3,4) facing W, a1 -> SW target (2,3) occupied.
  EXPECT_TRUE(stepCollides(map, {3, 4, 4}, 0, CornerCutting::Allow));
  // From (3,4) facing S, a3 -> SW target (2,3) occupied as well.
  EXPECT_TRUE(stepCollides(map, {3, 4, 6}, 2, CornerCutting::Allow));
  // From (1,4) facing E, a3 -> SE target (2,3) occupied.
  EXPECT_TRUE(stepCollides(map, {1, 4, 0}, 2, CornerCutting::Allow));
  // From (1,2) facing N, a3 -> NE target (2,3) occupied; from (1,1) facing N,
  // a3 -> NE targets (2,2), free, passing (2,1) and (1,2), both free.
  EXPECT_TRUE(stepCollides(map, {1, 2, 2}, 2, CornerCutting::Allow));
  EXPECT_FALSE(stepCollides(map, {1, 1, 2}, 2, CornerCutting::Forbid));
  // From (1,2) facing E, a1 -> NE target (2,3) occupied; from (1,3) facing E,
  // a3 -> SE targets (2,2), free, but passes (2,3): Forbid only.
  EXPECT_TRUE(stepCollides(map, {1, 2, 0}, 0, CornerCutting::Allow));
  EXPECT_FALSE(stepCollides(map, {1, 3, 0}, 2, CornerCutting::Allow));
  EXPECT_TRUE(stepCollides(map, {1, 3, 0}, 2, CornerCutting::Forbid));
}

// ---------------------------------------------------------------------------
// headingToward, pathLength
// ---------------------------------------------------------------------------

TEST(Motion, HeadingToward) {
  const GridCell o{0, 0};
  EXPECT_EQ(headingToward(o, {5, 0}), 0);
  EXPECT_EQ(headingToward(o, {3, 3}), 1);
  EXPECT_EQ(headingToward(o, {0, 5}), 2);
  EXPECT_EQ(headingToward(o, {-2, 2}), 3);
  EXPECT_EQ(headingToward(o, {-3, 0}), 4);  // atan2(0, -3) = π -> 4, not -4
  EXPECT_EQ(headingToward(o, {-2, -2}), 5);
  EXPECT_EQ(headingToward(o, {0, -2}), 6);
  EXPECT_EQ(headingToward(o, {4, -4}), 7);
  // Off-lattice directions round to the nearest heading:
  EXPECT_EQ(headingToward(o, {3, 1}), 0);    // 18.4° -> 0°
  EXPECT_EQ(headingToward(o, {2, 1}), 1);    // 26.6° -> 45°
  EXPECT_EQ(headingToward(o, {1, 3}), 2);    // 71.6° -> 90°
  EXPECT_EQ(headingToward(o, {-3, 1}), 4);   // 161.6° -> 180°
  EXPECT_EQ(headingToward(o, {-3, -1}), 4);  // -161.6° -> 180°
  EXPECT_EQ(headingToward(o, {1, -3}), 6);   // -71.6° -> 270°
  EXPECT_EQ(headingToward(o, {3, -1}), 0);   // -18.4° -> 0°
  EXPECT_EQ(headingToward(o, {2, -1}), 7);   // -26.6° -> 315°
  // Only the difference matters.
  EXPECT_EQ(headingToward({10, 7}, {12, 8}), 1);
  EXPECT_EQ(headingToward({10, 7}, {7, 7}), 4);
}

TEST(Motion, HeadingYawIsHTimesFortyFiveDegrees) {
  for (int h = 0; h < kHeadings; ++h) EXPECT_EQ(headingYaw(h), h * M_PI / 4.0) << h;
  EXPECT_EQ(headingYaw(0), 0.0);
  EXPECT_EQ(headingYaw(4), M_PI);
}

TEST(Motion, NearestHeadingRoundsAndWraps) {
  const double step = M_PI / 4.0;
  for (int h = -16; h <= 16; ++h) {
    EXPECT_EQ(nearestHeading(h * step), wrapHeading(h)) << h;
    EXPECT_EQ(nearestHeading(h * step + 0.49 * step), wrapHeading(h)) << h;
    EXPECT_EQ(nearestHeading(h * step - 0.49 * step), wrapHeading(h)) << h;
  }
  // An odd multiple of 22.5° rounds away from zero (std::lround): 0.5 -> 1,
  // -0.5 -> -1 = 7, 1.5 -> 2, -1.5 -> -2 = 6.
  EXPECT_EQ(nearestHeading(0.5 * step), 1);
  EXPECT_EQ(nearestHeading(-0.5 * step), 7);
  EXPECT_EQ(nearestHeading(1.5 * step), 2);
  EXPECT_EQ(nearestHeading(-1.5 * step), 6);
  EXPECT_EQ(nearestHeading(M_PI), 4);
  EXPECT_EQ(nearestHeading(-M_PI), 4);
  EXPECT_EQ(nearestHeading(-0.0), 0);
  // SE2's yaw range [-pi, pi) and the lattice's [0, 2 pi) meet.
  for (int h = 0; h < kHeadings; ++h)
    EXPECT_EQ(nearestHeading(std::remainder(headingYaw(h), 2.0 * M_PI)), h) << h;
}

TEST(Motion, LatticeHeadingAcceptsMultiplesOfFortyFiveDegreesOnly) {
  const double step = M_PI / 4.0;
  for (int h = -8; h <= 15; ++h) {
    ASSERT_TRUE(latticeHeading(h * step).has_value()) << h;
    EXPECT_EQ(*latticeHeading(h * step), wrapHeading(h)) << h;
  }
  // The tolerance is in units of 45°: just inside it is the heading, just
  // beyond it is not.
  const double inside = 0.9 * kLatticeHeadingTolerance * step;
  const double outside = 1.1 * kLatticeHeadingTolerance * step;
  EXPECT_EQ(latticeHeading(2 * step + inside), 2);
  EXPECT_EQ(latticeHeading(2 * step - inside), 2);
  EXPECT_EQ(latticeHeading(-inside), 0);
  EXPECT_EQ(latticeHeading(-inside), nearestHeading(-inside));
  EXPECT_FALSE(latticeHeading(2 * step + outside).has_value());
  EXPECT_FALSE(latticeHeading(-outside).has_value());
  EXPECT_FALSE(latticeHeading(0.5 * step).has_value());
  EXPECT_FALSE(latticeHeading(0.3).has_value());
}

TEST(Motion, PathLength) {
  EXPECT_DOUBLE_EQ(pathLength({}), 0.0);
  EXPECT_DOUBLE_EQ(pathLength({{3, 3, 0}}), 0.0);
  // (0,0) -> (1,0) -> (2,1) -> (2,2): 1 + √2 + 1.
  EXPECT_NEAR(pathLength({{0, 0, 0}, {1, 0, 0}, {2, 1, 1}, {2, 2, 2}}), 2.0 + kSqrt2, 1e-12);
  // Headings play no part: the same cells in another order of headings.
  EXPECT_NEAR(pathLength({{0, 0, 5}, {1, 0, 3}, {2, 1, 7}, {2, 2, 6}}), 2.0 + kSqrt2, 1e-12);
}

// ---------------------------------------------------------------------------
// Oracles
// ---------------------------------------------------------------------------

// Exhaustive enumeration of every action sequence up to `depth` steps that
// stops on first reaching the goal: the exact optimum when it has <= depth steps.
std::optional<double> bruteForceOptimum(const GridMap& map, const GridPose& start, GridCell goal,
                                        CornerCutting rule, int depth) {
  double best = std::numeric_limits<double>::infinity();
  std::function<void(const GridPose&, double, int)> go = [&](const GridPose& p, double len,
                                                             int left) {
    if (p.cell() == goal) {
      best = std::min(best, len);
      return;
    }
    if (left == 0 || len >= best) return;
    for (int a = 0; a < kActions; ++a) {
      if (stepCollides(map, p, a, rule)) continue;
      const GridPose n = kinematicStep(p, a);
      go(n, len + stepLength(n.heading), left - 1);
    }
  };
  if (map.occupied(start.cell()) || map.occupied(goal)) return std::nullopt;
  go(start, 0.0, depth);
  if (std::isinf(best)) return std::nullopt;
  return best;
}

// Bellman-Ford relaxation over (x, y, h) until nothing changes.
std::optional<double> relaxationOptimum(const GridMap& map, const GridPose& start, GridCell goal,
                                        CornerCutting rule) {
  if (map.occupied(start.cell()) || map.occupied(goal)) return std::nullopt;
  const int w = map.width(), h = map.height();
  auto idx = [&](int x, int y, int hd) { return (y * w + x) * kHeadings + hd; };
  std::vector<double> dist(static_cast<std::size_t>(w * h * kHeadings),
                           std::numeric_limits<double>::infinity());
  dist[idx(start.x, start.y, start.heading)] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int hd = 0; hd < kHeadings; ++hd) {
          const double d = dist[idx(x, y, hd)];
          if (std::isinf(d) || GridCell{x, y} == goal) continue;
          for (int a = 0; a < kActions; ++a) {
            const GridPose p{x, y, hd};
            if (stepCollides(map, p, a, rule)) continue;
            const GridPose n = kinematicStep(p, a);
            const double nd = d + stepLength(n.heading);
            double& slot = dist[idx(n.x, n.y, n.heading)];
            if (nd < slot - 1e-12) {
              slot = nd;
              changed = true;
            }
          }
        }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int hd = 0; hd < kHeadings; ++hd) best = std::min(best, dist[idx(goal.x, goal.y, hd)]);
  if (std::isinf(best)) return std::nullopt;
  return best;
}

// Replays `actions` from `start`; checks no collision and returns the end pose
// and the length travelled.
void expectValidPath(const GridMap& map, const GridPose& start, GridCell goal, CornerCutting rule,
                     const OptimalPath& path) {
  GridPose p = start;
  std::vector<GridPose> poses{p};
  for (std::size_t i = 0; i < path.actions.size(); ++i) {
    const int a = path.actions[i];
    ASSERT_GE(a, 0);
    ASSERT_LT(a, kActions);
    ASSERT_FALSE(stepCollides(map, p, a, rule)) << "action " << i << " collides";
    p = kinematicStep(p, a);
    poses.push_back(p);
    if (i + 1 < path.actions.size()) {
      EXPECT_NE(p.cell(), goal) << "goal reached early";
    }
  }
  EXPECT_EQ(p.cell(), goal);
  EXPECT_NEAR(pathLength(poses), path.length, 1e-9);
}

// ---------------------------------------------------------------------------
// motionModelOptimum / motionModelOptimalLength on hand-solvable maps
// ---------------------------------------------------------------------------

TEST(ShortestPath, StraightLine) {
  // 6x3 map, (0,1) facing east, goal (5,1): five forward steps, length 5.
  // Any path needs >= 5 steps (dx = 5) of length >= 1, and length 5 forces
  // all of them to be axis steps with dx = +1: the unique optimum.
  const GridMap map(6, 3);
  const auto opt = motionModelOptimum(map, {0, 1, 0}, {5, 1}, CornerCutting::Allow);
  ASSERT_TRUE(opt.has_value());
  EXPECT_NEAR(opt->length, 5.0, 1e-12);
  EXPECT_EQ(opt->actions, (std::vector<int>{1, 1, 1, 1, 1}));
  const auto len = motionModelOptimalLength(map, {0, 1, 0}, {5, 1}, CornerCutting::Forbid);
  ASSERT_TRUE(len.has_value());
  EXPECT_NEAR(*len, 5.0, 1e-12);
}

TEST(ShortestPath, DiagonalLine) {
  // 4x4, (0,0) facing NE, goal (3,3): three a2 steps, 3√2.
  const GridMap map(4, 4);
  const auto opt = motionModelOptimum(map, {0, 0, 1}, {3, 3}, CornerCutting::Forbid);
  ASSERT_TRUE(opt.has_value());
  EXPECT_NEAR(opt->length, 3.0 * kSqrt2, 1e-12);
  EXPECT_EQ(opt->actions, (std::vector<int>{1, 1, 1}));
}

TEST(ShortestPath, StartOnGoal) {
  const GridMap map(3, 3);
  const auto opt = motionModelOptimum(map, {1, 1, 3}, {1, 1}, CornerCutting::Allow);
  ASSERT_TRUE(opt.has_value());
  EXPECT_DOUBLE_EQ(opt->length, 0.0);
  EXPECT_TRUE(opt->actions.empty());
}

TEST(ShortestPath, GoalDirectlyBesideNeedsALoop) {
  // 9x9 empty map, robot (4,4) facing east, goal (4,5) directly to its left.
  // The robot cannot turn on the spot. Step directions h1..hn must satisfy
  // |h_k - h_{k-1}| <= 1 (mod 8) with h_0 = 0 and sum to (0, 1).
  // The eight heading vectors of a full circle sum to (0, 0), so a circle
  // with the S step (heading 6, (0,-1)) left out sums to (0, +1). Run
  // counter-clockwise starting one step to the right, 7,0,1,2,3,4,5, it obeys
  // the turn limit from h_0 = 0: a3 once, then a1 six times. Its length is
  // 4 diagonals (7,1,3,5) + 3 axis steps (0,2,4) = 3 + 4√2 ≈ 8.657.
  // (A pure left loop 1,1,2,...,7 would cost 3 + 5√2.) The exhaustive
  // enumeration below confirms that nothing with <= 9 actions is shorter and
  // that this sequence is the only optimum.
  const GridMap map(9, 9);
  const GridPose start{4, 4, 0};
  const GridCell goal{4, 5};
  const double expected = 3.0 + 4.0 * kSqrt2;
  const auto brute = bruteForceOptimum(map, start, goal, CornerCutting::Allow, 9);
  ASSERT_TRUE(brute.has_value());
  EXPECT_NEAR(*brute, expected, 1e-9);
  for (CornerCutting rule : {CornerCutting::Allow, CornerCutting::Forbid}) {
    SCOPED_TRACE(toString(rule));
    const auto opt = motionModelOptimum(map, start, goal, rule);
    ASSERT_TRUE(opt.has_value());
    EXPECT_NEAR(opt->length, expected, 1e-9);
    EXPECT_EQ(opt->actions, (std::vector<int>{2, 0, 0, 0, 0, 0, 0}));
    expectValidPath(map, start, goal, rule, *opt);
    const auto len = motionModelOptimalLength(map, start, goal, rule);
    ASSERT_TRUE(len.has_value());
    EXPECT_NEAR(*len, expected, 1e-9);
  }
}

TEST(ShortestPath, UnreachableGoalIsNullopt) {
  // Goal (4,4) walled in by (3,4), (3,3), (4,3): no neighbour of it is free.
  GridMap map(5, 5);
  map.setOccupied(3, 4, true);
  map.setOccupied(3, 3, true);
  map.setOccupied(4, 3, true);
  for (CornerCutting rule : {CornerCutting::Allow, CornerCutting::Forbid}) {
    EXPECT_FALSE(motionModelOptimum(map, {0, 0, 1}, {4, 4}, rule).has_value());
    EXPECT_FALSE(motionModelOptimalLength(map, {0, 0, 1}, {4, 4}, rule).has_value());
  }
  // An occupied goal or an occupied start is unreachable too.
  EXPECT_FALSE(motionModelOptimalLength(map, {0, 0, 1}, {3, 3}, CornerCutting::Allow));
  EXPECT_FALSE(motionModelOptimalLength(map, {3, 3, 1}, {0, 0}, CornerCutting::Allow));
}

TEST(ShortestPath, SqueezeBetweenObstaclesOnlyUnderAllow) {
  // 3x3, (0,0) facing NE, obstacles (1,0) and (0,1). Allow: a2 straight to
  // (1,1), length √2. Forbid: that diagonal passes both obstacles, and a1
  // (-> (0,1)) and a3 (-> (1,0)) hit them: no move at all, so unreachable.
  GridMap map(3, 3);
  map.setOccupied(1, 0, true);
  map.setOccupied(0, 1, true);
  const auto allow = motionModelOptimum(map, {0, 0, 1}, {1, 1}, CornerCutting::Allow);
  ASSERT_TRUE(allow.has_value());
  EXPECT_NEAR(allow->length, kSqrt2, 1e-12);
  EXPECT_EQ(allow->actions, (std::vector<int>{1}));
  EXPECT_FALSE(motionModelOptimum(map, {0, 0, 1}, {1, 1}, CornerCutting::Forbid).has_value());
}

TEST(ShortestPath, ForbidMakesADetour) {
  // 4x4, (0,0) facing NE, one obstacle at (1,0), goal (2,2).
  // Allow: a2, a2 via (1,1): 2√2 ≈ 2.828.
  // Forbid: the first diagonal passes (1,0), so the first step must be a1 to
  // (0,1) facing N. Any 3-step path summing to (2,2) is one diagonal plus
  // (1,0) and (0,1): 2 + √2; 2-step paths are only the blocked (1,1)+(1,1),
  // and 4 steps cost >= 4. From heading N, (1,0) cannot come next, so the
  // unique optimum is (0,1) -> NE to (1,2) (passing (1,1), (0,2): free) -> E
  // to (2,2): actions a1, a3, a3, length 2 + √2 ≈ 3.414.
  GridMap map(4, 4);
  map.setOccupied(1, 0, true);
  const GridPose start{0, 0, 1};
  const auto allow = motionModelOptimum(map, start, {2, 2}, CornerCutting::Allow);
  ASSERT_TRUE(allow.has_value());
  EXPECT_NEAR(allow->length, 2.0 * kSqrt2, 1e-12);
  EXPECT_EQ(allow->actions, (std::vector<int>{1, 1}));
  const auto forbid = motionModelOptimum(map, start, {2, 2}, CornerCutting::Forbid);
  ASSERT_TRUE(forbid.has_value());
  EXPECT_NEAR(forbid->length, 2.0 + kSqrt2, 1e-12);
  EXPECT_EQ(forbid->actions, (std::vector<int>{0, 2, 2}));
  EXPECT_NEAR(*motionModelOptimalLength(map, start, {2, 2}, CornerCutting::Forbid), 2.0 + kSqrt2,
              1e-12);
}

// ---------------------------------------------------------------------------
// Random maps: Dijkstra vs relaxation, and ReachabilityChecker vs Dijkstra
// ---------------------------------------------------------------------------

TEST(ShortestPath, RandomMapsAgreeWithOracles) {
  Rng rng(20240601);
  ReachabilityChecker checker;  // reused across maps of different sizes
  int reachable = 0, unreachable = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = rng.uniformInt(3, 8), h = rng.uniformInt(3, 8);
    GridMap map(w, h);
    const double density = 0.1 + 0.3 * rng.uniform01();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) map.setOccupied(x, y, rng.bernoulli(density));
    const GridPose start{rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1), rng.uniformInt(0, 7)};
    const GridCell goal{rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1)};
    map.setOccupied(start.x, start.y, false);
    if (trial % 10 != 0) map.setOccupied(goal.x, goal.y, false);  // sometimes an occupied goal
    const CornerCutting rule = trial % 2 ? CornerCutting::Forbid : CornerCutting::Allow;
    SCOPED_TRACE(::testing::Message() << "trial " << trial);

    const auto len = motionModelOptimalLength(map, start, goal, rule);
    const auto opt = motionModelOptimum(map, start, goal, rule);
    const auto oracle = relaxationOptimum(map, start, goal, rule);
    const bool reach = checker.reachable(map, start, goal, rule);
    ASSERT_EQ(len.has_value(), oracle.has_value());
    ASSERT_EQ(opt.has_value(), oracle.has_value());
    EXPECT_EQ(reach, oracle.has_value());
    const auto to_goal = costToGoal(map, goal, rule);
    const double reverse =
        to_goal[static_cast<std::size_t>((start.y * w + start.x) * kHeadings + start.heading)];
    if (start.cell() == goal) {
      EXPECT_EQ(reverse, map.occupied(goal) ? std::numeric_limits<double>::infinity() : 0.0);
    } else {
      EXPECT_EQ(std::isfinite(reverse), oracle.has_value());
      if (oracle) {
        EXPECT_NEAR(reverse, *oracle, 1e-9);
      }
    }
    if (oracle) {
      ++reachable;
      EXPECT_NEAR(*len, *oracle, 1e-9);
      EXPECT_NEAR(opt->length, *oracle, 1e-9);
      expectValidPath(map, start, goal, rule, *opt);
    } else {
      ++unreachable;
    }
  }
  // Both branches must have been exercised for the comparison to mean anything.
  EXPECT_GT(reachable, 40);
  EXPECT_GT(unreachable, 20);
}

}  // namespace
}  // namespace qplan::grid
