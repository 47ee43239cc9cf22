// qplan_example_hybrid: hybrid mode (issue #4 §4). A global RRTConnect path
// on the known map is cut into waypoints every ~3 cells; obstacles the global
// map did not have are then added on that path, and the learned local policy
// (LocalPolicyStepper) drives between the waypoints on the true world.
//
// Usage: qplan_example_hybrid [RUNS=20] [MAP.map]
//   RUNS seeded runs (seeds 1..RUNS) on an empty 21x21 grid, or on a MovingAI
//   map. The policy is issue #2's recommended empty-map policy.
// Measured (seeds 1..N): empty 21x21 + 3 new cells 20/20, 198/200; on
// room-32-32-4.map only 1/100: the steps are mostly Blocked at walls, not yet
// diagnosed (the motion-validator mask did not change it).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "hybrid_mode.hpp"
#include "qplan/maps/map_files.hpp"

int main(int argc, char** argv) {
  try {
    const int runs = argc > 1 ? std::atoi(argv[1]) : 20;
    if (runs <= 0) {
      std::fprintf(stderr, "usage: %s [RUNS=20] [MAP.map]\n", argv[0]);
      return 2;
    }
    // OMPL's sampler seed is global and must be set before any sampler
    // exists; with it and the per-run seeds the whole output is reproducible.
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // no per-solve chatter

    const qplan::GridMap map =
        argc > 2 ? qplan::maps::loadMovingAiMap(argv[2]) : qplan::GridMap(21, 21);
    const std::string src = QPLAN_SOURCE_DIR;
    const auto config = qplan::bridge::policyPlannerConfigFromFile(
        src + "/docs/results/weights/qplan-empty-seed1.yaml",
        src + "/docs/results/weights/qplan-empty-seed1.qpw", map.resolution());

    std::printf("map %dx%d, %d runs\n", map.width(), map.height(), runs);
    std::printf("%4s %-9s %-9s %6s %6s %8s %9s %7s\n", "run", "start", "goal", "global", "reached",
                "steps", "length", "wp");
    int successes = 0;
    for (int r = 1; r <= runs; ++r) {
      const qplan::examples::HybridRun run =
          qplan::examples::runHybrid(map, config, static_cast<std::uint64_t>(r));
      successes += run.reached_goal ? 1 : 0;
      const std::string s = std::to_string(run.start.x) + "," + std::to_string(run.start.y);
      const std::string g = std::to_string(run.goal.x) + "," + std::to_string(run.goal.y);
      std::printf("%4d %-9s %-9s %6s %7s %8d %9.2f %3d/%-3d (skipped %d)\n", r, s.c_str(),
                  g.c_str(), run.global_solved ? "yes" : "no", run.reached_goal ? "yes" : "no",
                  run.steps, run.path_length, run.waypoints_reached, run.waypoints,
                  run.waypoints_skipped);
    }
    std::printf("success rate: %d/%d (%.1f%%)\n", successes, runs, 100.0 * successes / runs);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
