// docs/reliability.md, "Sizes that fit": one episode on a map of the documented maximum size (4096
// x 4096, 20% obstacles) runs from reset to success, with deadlock detection, and reports the
// optimum that a full search finds on a small window of the same map. (The old per-episode searches
// covered the whole map and held about 3 GB; no wall time is asserted here, docs/benchmarks.md has
// the timings.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <vector>

#include "grid_env.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/params.hpp"
#include "sector_sensor.hpp"

namespace qplan::plugins {
namespace {

// Fewest actions by a plain breadth-first search over every pose of `map`.
int referenceMinSteps(const GridMap& map, const GridPose& start, GridCell goal) {
  const int w = map.width();
  auto index = [w](const GridPose& p) { return (p.y * w + p.x) * grid::kHeadings + p.heading; };
  std::vector<int> depth(static_cast<std::size_t>(w) * map.height() * grid::kHeadings, -1);
  std::vector<GridPose> frontier{start};
  depth[static_cast<std::size_t>(index(start))] = 0;
  for (std::size_t head = 0; head < frontier.size(); ++head) {
    const GridPose p = frontier[head];
    for (int a = 0; a < grid::kActions; ++a) {
      if (grid::stepCollides(map, p, a, CornerCutting::Allow)) continue;
      const GridPose n = grid::kinematicStep(p, a);
      const int d = depth[static_cast<std::size_t>(index(p))] + 1;
      if (n.cell() == goal) return d;
      if (depth[static_cast<std::size_t>(index(n))] >= 0) continue;
      depth[static_cast<std::size_t>(index(n))] = d;
      frontier.push_back(n);
    }
  }
  return -1;
}

TEST(GridEnvBigMap, AnEpisodeOnTheMaximumMapCompletesWithTheSmallWindowsOptimum) {
  auto sensor = std::make_unique<SectorSensor>();
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  Params params("env");
  params.set("width", 4096).set("height", 4096).set("generator", "dense");
  GridEnv env;
  env.configure(params, adoptInProcess<Sensor>(std::move(sensor)));

  // The first seed whose start and goal are at most 1000 cells apart on each
  // axis, so that the reference search runs on a window of about 1000^2.
  constexpr int kSpan = 1000, kMargin = 32;
  const ResetOptions detect{true};
  std::uint64_t seed = 0;
  for (;; ++seed) {
    ASSERT_LT(seed, 100u) << "no task with start and goal within " << kSpan << " cells";
    env.reset(seed, detect);
    const GridEpisode& e = env.gridEpisode();
    if (std::abs(e.goal.x - e.start.x) <= kSpan && std::abs(e.goal.y - e.start.y) <= kSpan) break;
  }
  const GridEpisode& e = env.gridEpisode();
  ASSERT_EQ(e.map.width(), 4096);
  ASSERT_NEAR(e.map.occupiedCount() / (4096.0 * 4096.0), 0.20, 1e-3);

  // Drive one shortest path to the goal.
  const auto optimum = grid::motionModelOptimum(e.map, e.start, e.goal, CornerCutting::Allow);
  ASSERT_TRUE(optimum.has_value());
  ASSERT_FALSE(optimum->actions.empty());
  for (std::size_t i = 0; i < optimum->actions.size(); ++i) {
    const StepResult r = env.step(optimum->actions[i]);
    const bool last = i + 1 == optimum->actions.size();
    ASSERT_EQ(r.outcome, last ? Outcome::Success : Outcome::Running) << "step " << i;
  }
  const EpisodeMetrics m = env.episodeMetrics(true);
  EXPECT_EQ(m.path_length, grid::pathLength(e.poses));

  // The window: start and goal's bounding box plus a margin, everything
  // outside it a wall. Its paths are paths of the big map, and it holds the
  // path just driven, so its optimum is the big map's.
  const int x0 = std::max(0, std::min(e.start.x, e.goal.x) - kMargin);
  const int y0 = std::max(0, std::min(e.start.y, e.goal.y) - kMargin);
  const int x1 = std::min(4095, std::max(e.start.x, e.goal.x) + kMargin);
  const int y1 = std::min(4095, std::max(e.start.y, e.goal.y) + kMargin);
  for (const GridPose& p : e.poses) {
    ASSERT_TRUE(p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) << "path leaves the window";
  }
  GridMap window(x1 - x0 + 1, y1 - y0 + 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) window.setOccupied(x - x0, y - y0, e.map.occupied(x, y));
  const GridPose start{e.start.x - x0, e.start.y - y0, e.start.heading};
  const GridCell goal{e.goal.x - x0, e.goal.y - y0};
  const auto to_goal = grid::costToGoal(window, goal, CornerCutting::Allow);  // full Dijkstra
  const double reference = to_goal[static_cast<std::size_t>(
      (start.y * window.width() + start.x) * grid::kHeadings + start.heading)];
  EXPECT_NEAR(m.optimal_length, reference, 1e-9);
  EXPECT_NEAR(m.path_length, m.optimal_length, 1e-9);
  EXPECT_EQ(m.optimal_steps, referenceMinSteps(window, start, goal));
}

}  // namespace
}  // namespace qplan::plugins
