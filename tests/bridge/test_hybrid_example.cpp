// Hybrid mode (issue #4 §4, examples/hybrid_mode.hpp): RRTConnect on the known
// map, new obstacle cells on its optimal path, and the learned local policy
// driving between the waypoints on the true world.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "hybrid_mode.hpp"
#include "qplan/maps/map_files.hpp"

using namespace qplan;

namespace {

struct Rate {
  int reached = 0, invalidated = 0, runs = 0;
};

// Every `stride`-th row: .scen files list rows by increasing length, so a
// stride samples short and long rows alike.
Rate runScenario(const std::string& name, int stride, int new_obstacles) {
  const std::string dir = QPLAN_SHARED_DATA_DIR "/movingai/";
  const GridMap map = maps::loadMovingAiMap(dir + name + ".map");
  const auto scen = maps::loadMovingAiScenario(dir + name + "-random-1.scen", map);
  const auto local = examples::defaultLocalPolicy();
  examples::HybridRunSettings settings;
  settings.new_obstacles = new_obstacles;
  Rate rate;
  for (int r = 0; r < static_cast<int>(scen.size()); r += stride) {
    const auto& row = scen[static_cast<std::size_t>(r)];
    const examples::HybridRun run =
        examples::runHybrid(map, local, {row.start, row.goal}, r + 1, settings);
    ++rate.runs;
    rate.reached += run.reached_goal ? 1 : 0;
    rate.invalidated += run.plan_invalidated ? 1 : 0;
  }
  std::printf("hybrid, %s, %d new obstacles: %d/%d reached; plan crossed a new obstacle in %d\n",
              name.c_str(), new_obstacles, rate.reached, rate.runs, rate.invalidated);
  return rate;
}

}  // namespace

TEST(HybridExample, RoomScenarioRowsWithNewObstacles) {
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Rate rate = runScenario("room-32-32-4", 4, 3);  // 86 rows
  EXPECT_GE(rate.invalidated, rate.runs / 4);           // the new cells do block global plans
  // All 341 rows: 100.0% (qplan_example_hybrid, docs/ompl-bridge.md).
  EXPECT_GE(rate.reached, 0.9 * rate.runs);
}

TEST(HybridExample, MazeScenarioRowsWithNewObstacles) {
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Rate rate = runScenario("maze-32-32-2", 4, 3);  // 84 rows
  EXPECT_GE(rate.invalidated, rate.runs / 2);
  // All 333 rows: 97.6%.
  EXPECT_GE(rate.reached, 0.9 * rate.runs);
}
