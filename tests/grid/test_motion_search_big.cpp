// Issue #10: the motion-model searches on maps of the documented maximum
// size (4096 x 4096). Their work and memory follow the part of the map the
// search needs, and their results are those of the same search on a small
// map: bit for bit, since the length is the smallest floating-point sum of
// step lengths over all paths, whatever the order of the search.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/rng.hpp"

namespace qplan::grid {
namespace {

constexpr int kBig = 4096;

// The small map copied into a kBig x kBig map at (ox, oy), inside a ring of
// occupied cells, so that no path can leave the copy.
void embed(const GridMap& small, GridMap& big, int ox, int oy) {
  for (int y = -1; y <= small.height(); ++y)
    for (int x = -1; x <= small.width(); ++x) {
      const bool ring = x < 0 || y < 0 || x == small.width() || y == small.height();
      big.setOccupied(ox + x, oy + y, ring || small.occupied(x, y));
    }
}

TEST(MotionModelSearchBigMap, EmbeddedTasksGiveTheSmallMapsResultsBitForBit) {
  Rng rng(20261216);
  GridMap big(kBig, kBig);
  MotionModelSearch on_big;  // reused across tasks, as grid_env does
  int reachable = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = rng.uniformInt(3, 24), h = rng.uniformInt(3, 24);
    GridMap small(w, h);
    const double density = 0.1 + 0.3 * rng.uniform01();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) small.setOccupied(x, y, rng.bernoulli(density));
    const GridPose start{rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1), rng.uniformInt(0, 7)};
    const GridCell goal{rng.uniformInt(0, w - 1), rng.uniformInt(0, h - 1)};
    small.setOccupied(start.x, start.y, false);
    small.setOccupied(goal.x, goal.y, false);
    const CornerCutting rule = trial % 2 ? CornerCutting::Forbid : CornerCutting::Allow;
    const int ox = 1 + rng.uniformInt(0, kBig - w - 2), oy = 1 + rng.uniformInt(0, kBig - h - 2);
    embed(small, big, ox, oy);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", " << w << "x" << h << " at (" << ox
                                      << ", " << oy << ")");
    const GridPose big_start{start.x + ox, start.y + oy, start.heading};
    const GridCell big_goal{goal.x + ox, goal.y + oy};

    const auto length = motionModelOptimalLength(small, start, goal, rule);
    const auto big_length = on_big.optimalLength(big, big_start, big_goal, rule);
    ASSERT_EQ(big_length.has_value(), length.has_value());
    // What the search stored stays within the copy's 8x8 tiles.
    EXPECT_LE(on_big.touchedCells(), static_cast<std::size_t>((w + 2 + 16) * (h + 2 + 16)));
    const auto steps = motionModelMinSteps(small, start, goal, rule);
    const auto big_steps = on_big.minSteps(big, big_start, big_goal, rule);
    ASSERT_EQ(big_steps.has_value(), steps.has_value());
    EXPECT_EQ(on_big.reachable(big, big_start, big_goal, rule), length.has_value());
    if (length) {
      ++reachable;
      EXPECT_EQ(*big_length, *length);  // bit for bit
      EXPECT_EQ(*big_steps, *steps);
      // The full reverse Dijkstra on the small map, an independent search.
      const auto to_goal = costToGoal(small, goal, rule);
      if (start.cell() != goal) {
        EXPECT_NEAR(
            *length,
            to_goal[static_cast<std::size_t>((start.y * w + start.x) * kHeadings + start.heading)],
            1e-9);
      }
      const auto path = on_big.optimum(big, big_start, big_goal, rule);
      ASSERT_TRUE(path.has_value());
      EXPECT_EQ(path->length, *length);
      GridPose p = big_start;
      std::vector<GridPose> poses{p};
      for (int a : path->actions) {
        ASSERT_FALSE(stepCollides(big, p, a, rule));
        p = kinematicStep(p, a);
        poses.push_back(p);
      }
      EXPECT_EQ(p.cell(), big_goal);
      EXPECT_NEAR(pathLength(poses), *length, 1e-9);
    } else {
      ++unreachable;
    }
    for (int y = -1; y <= h; ++y)  // free the copy and its ring again
      for (int x = -1; x <= w; ++x) big.setOccupied(ox + x, oy + y, false);
  }
  EXPECT_GT(reachable, 20);
  EXPECT_GT(unreachable, 3);
}

TEST(MotionModelSearchBigMap, LongStraightAndDiagonalRunsOnAnEmptyMaximumMap) {
  const GridMap map(kBig, kBig);
  MotionModelSearch search;
  // Due east along the bottom row: 4095 axis steps, a unique optimum.
  const auto east = search.optimalLength(map, {0, 0, 0}, {kBig - 1, 0}, CornerCutting::Allow);
  ASSERT_TRUE(east.has_value());
  EXPECT_EQ(*east, kBig - 1.0);
  EXPECT_EQ(search.minSteps(map, {0, 0, 0}, {kBig - 1, 0}, CornerCutting::Allow), kBig - 1);
  // Corner to corner along the diagonal: 4095 diagonal steps.
  const auto diagonal =
      search.optimalLength(map, {0, 0, 1}, {kBig - 1, kBig - 1}, CornerCutting::Forbid);
  ASSERT_TRUE(diagonal.has_value());
  EXPECT_NEAR(*diagonal, (kBig - 1) * std::sqrt(2.0), 1e-8);
  EXPECT_EQ(search.minSteps(map, {0, 0, 1}, {kBig - 1, kBig - 1}, CornerCutting::Forbid), kBig - 1);
  EXPECT_TRUE(search.reachable(map, {0, 0, 2}, {kBig - 1, kBig - 1}, CornerCutting::Allow));
  // Facing west in the corner, every action leaves the map.
  EXPECT_FALSE(search.reachable(map, {0, 0, 4}, {kBig - 1, kBig - 1}, CornerCutting::Allow));
}

}  // namespace
}  // namespace qplan::grid
