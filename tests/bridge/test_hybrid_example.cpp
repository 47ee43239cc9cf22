// Hybrid mode (issue #4 §4, examples/hybrid_mode.hpp): a global RRTConnect
// path on an empty 21x21 map, new obstacle cells placed on it afterwards, and
// the learned local policy driving between the waypoints on the true world.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "hybrid_mode.hpp"

using namespace qplan;

TEST(HybridExample, EmptyMapWithNewObstacles) {
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string src = QPLAN_SOURCE_DIR;
  const auto config =
      bridge::policyPlannerConfigFromFile(src + "/docs/results/weights/qplan-empty-seed1.yaml",
                                          src + "/docs/results/weights/qplan-empty-seed1.qpw");
  const GridMap map(21, 21);
  constexpr int kRuns = 20;
  int reached = 0;
  for (int seed = 1; seed <= kRuns; ++seed) {
    const examples::HybridRun run = examples::runHybrid(map, config, seed);
    EXPECT_TRUE(run.global_solved) << seed;
    EXPECT_GE(run.waypoints, 2) << seed;
    if (run.reached_goal) ++reached;
  }
  const double rate = static_cast<double>(reached) / kRuns;
  std::printf("hybrid, empty 21x21 + 3 new obstacles: %d/%d (%.0f%%)\n", reached, kRuns,
              100.0 * rate);
  // Measured: 20/20 (1.00) here, 198/200 over seeds 1..200; margin 0.15.
  EXPECT_GE(rate, 0.85);
}
