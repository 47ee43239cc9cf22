// qplan_example_hybrid: hybrid mode (docs/ompl-bridge.md, "HybridPlanner").
// RRTConnect plans on the
// map the robot knows; cells of that map's optimal path then become obstacles
// of the true world, and the learned local policy (the qplan curriculum's dense-stage
// Double BP Q policy) drives between waypoints every 3 cells on the true
// world, re-planning globally when it is stuck.
//
// Usage: qplan_example_hybrid MAP.map [SCEN.scen] [--new-obstacles N] [--rows K]
//                             [--spacing CELLS] [--no-turning]
//   Runs every row of the MovingAI scenario (or the first K), or 100 seeded
//   random start/goal pairs when no scenario is given, and prints each run and
//   the success rate. The robot is a circle of 0.25 cells (the grid's
//   no-corner-cutting rule, as MovingAI's optimal lengths assume).
//   N is 0..1000000, K is 1..1000000, CELLS is 1..10000.
// Exit codes: 0 done, 1 an error (the message names the file), 2 a usage
// error (the message names the argument and its range).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "hybrid_mode.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"

namespace {

constexpr int kExitUsage = 2;

int usage(const char* argv0, const std::string& problem = {}) {
  if (!problem.empty()) std::fprintf(stderr, "%s: %s\n", argv0, problem.c_str());
  std::fprintf(stderr,
               "usage: %s MAP.map [SCEN.scen] [--new-obstacles N] [--rows K] [--spacing CELLS] "
               "[--no-turning]\n",
               argv0);
  return kExitUsage;
}

/// The whole of `text` as an integer in [lo, hi], or nothing (overflow,
/// trailing characters, out of range).
std::optional<long> integerIn(const char* text, long lo, long hi) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi) return std::nullopt;
  return v;
}

/// The whole of `text` as a finite number in [lo, hi], or nothing.
std::optional<double> numberIn(const char* text, double lo, double hi) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < lo || v > hi)
    return std::nullopt;
  return v;
}

/// Random tasks: draws per wanted task before giving up (a map whose free
/// cells are not connected in pairs would otherwise be drawn from for ever).
constexpr int kDrawsPerRandomTask = 1000;

}  // namespace

int main(int argc, char** argv) {
  using namespace qplan;
  try {
    std::vector<std::string> positional;
    examples::HybridRunSettings settings;
    int max_rows = -1;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--no-turning") {
        settings.planner.turn_in_place = false;
      } else if (arg == "--spacing" && i + 1 < argc) {
        const auto v = numberIn(argv[++i], 1.0, 10000.0);
        if (!v)
          return usage(argv[0], "--spacing " + std::string(argv[i]) +
                                    ": expected a number of cells in [1, 10000]");
        settings.planner.waypoint_spacing = *v;
      } else if ((arg == "--new-obstacles" || arg == "--rows") && i + 1 < argc) {
        // --new-obstacles: at most bridge::kMaxNewObstacles (placeNewObstacles).
        const long lo = arg == "--rows" ? 1 : 0;
        const long hi = arg == "--rows" ? 1000000 : bridge::kMaxNewObstacles;
        const auto v = integerIn(argv[++i], lo, hi);
        if (!v)
          return usage(argv[0], arg + " " + argv[i] + ": expected a whole number in [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
        (arg == "--rows" ? max_rows : settings.new_obstacles) = static_cast<int>(*v);
      } else if (arg == "--spacing" || arg == "--new-obstacles" || arg == "--rows") {
        return usage(argv[0], arg + ": expected a value");
      } else if (!arg.empty() && arg[0] == '-') {
        return usage(argv[0], "unknown option " + arg);
      } else {
        positional.push_back(arg);
      }
    }
    if (positional.empty()) return usage(argv[0], "expected a MovingAI map");
    if (positional.size() > 2) return usage(argv[0], "unexpected argument " + positional[2]);
    // OMPL's sampler seed is global and must be set before any sampler
    // exists; with it and the per-run seeds the whole output is reproducible.
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    if (const auto format = maps::mapFormatByExtension(positional[0]);
        format && *format != maps::MapFormat::MovingAi)
      return usage(argv[0], positional[0] + " is a " + maps::toString(*format) +
                                "; this example reads only MovingAI maps (qplan plan and qplan "
                                "bench read every format)");
    const GridMap map = maps::loadMovingAiMap(positional[0]);
    std::vector<examples::HybridTask> tasks;
    if (positional.size() == 2) {
      for (const auto& row : maps::loadMovingAiScenario(positional[1], map))
        tasks.push_back({row.start, row.goal});
    } else {
      Rng rng(1);
      constexpr std::size_t kRandomTasks = 100;
      for (long draws = 0; tasks.size() < kRandomTasks; ++draws) {
        if (draws == kDrawsPerRandomTask * static_cast<long>(kRandomTasks))
          throw Error(positional[0] + ": no " + std::to_string(kRandomTasks) +
                      " random start/goal pairs of distinct connected free cells in " +
                      std::to_string(draws) + " draws (found " + std::to_string(tasks.size()) +
                      "); give a scenario file");
        const GridCell s{rng.uniformInt(0, map.width() - 1), rng.uniformInt(0, map.height() - 1)};
        const GridCell g{rng.uniformInt(0, map.width() - 1), rng.uniformInt(0, map.height() - 1)};
        if (!map.occupied(s) && !map.occupied(g) && !(s == g) &&
            maps::octileShortestPath(map, s, g))
          tasks.push_back({s, g});
      }
    }
    if (max_rows >= 0 && static_cast<std::size_t>(max_rows) < tasks.size())
      tasks.resize(static_cast<std::size_t>(max_rows));

    const auto local = examples::defaultLocalPolicy(map.resolution());
    std::printf("map %s (%dx%d), %zu tasks, %d new obstacles per run\n", positional[0].c_str(),
                map.width(), map.height(), tasks.size(), settings.new_obstacles);
    std::printf("%4s %-7s %-7s %7s %9s %6s %8s %7s %6s\n", "run", "start", "goal", "reached",
                "invalid", "plans", "steps", "length", "wp");
    int successes = 0, invalidated = 0;
    for (std::size_t r = 0; r < tasks.size(); ++r) {
      const auto& t = tasks[r];
      const examples::HybridRun run = examples::runHybrid(map, local, t, r + 1, settings);
      successes += run.reached_goal ? 1 : 0;
      invalidated += run.plan_invalidated ? 1 : 0;
      const std::string s = std::to_string(t.start.x) + "," + std::to_string(t.start.y);
      const std::string g = std::to_string(t.goal.x) + "," + std::to_string(t.goal.y);
      std::printf("%4zu %-7s %-7s %7s %9s %6d %8d %7.2f %3d/%d\n", r + 1, s.c_str(), g.c_str(),
                  run.reached_goal ? "yes" : "no", run.plan_invalidated ? "yes" : "no",
                  run.report.global_plans, run.report.policy_steps, run.path_length,
                  run.report.waypoints_reached, run.report.waypoints);
    }
    const double n = static_cast<double>(tasks.size());
    std::printf(
        "success rate: %d/%zu (%.1f%%); global plan crossed a new obstacle in %d (%.1f%%)\n",
        successes, tasks.size(), 100.0 * successes / n, invalidated, 100.0 * invalidated / n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
