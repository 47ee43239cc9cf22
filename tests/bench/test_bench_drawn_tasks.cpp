// `qplan bench` task sets without a .scen (issue #11 §3): `map` (any format)
// + `tasks: {count, seed, min_distance}` draws reachable start/goal pairs; a
// `.scen` pairs with MovingAI maps only; bad task sets are ConfigErrors
// naming the file and key, before anything is written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "bench_scratch.hpp"
#include "qplan/bench/bench.hpp"
#include "qplan/bench/bench_config.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"

namespace fs = std::filesystem;
using namespace qplan;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
const std::string kData = kSrc + "/tests/data/real_maps";

struct Scratch : qplan_test::BenchScratch {
  Scratch() : BenchScratch("drawn") {}
};

std::string config(const std::string& task_sets) {
  return "robot_radius: 0.25\ntime_limit: 0.5\ntask_sets:\n" + task_sets +
         "planners:\n  GridAStar: {type: grid_astar}\n  RRTConnect: {type: ompl}\n";
}

std::string drawnSet(const std::string& name, const std::string& map, int count,
                     const std::string& extra = "") {
  return "  " + name + ":\n    map: " + map + "\n    tasks: {count: " + std::to_string(count) +
         ", seed: 5, min_distance: 10" + extra + "}\n";
}

std::string errorOf(const std::string& config_path) {
  try {
    bench::readBenchConfig(config_path, {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "'" << (haystack) << "' does not contain '" << (needle) << "'"

}  // namespace

TEST(BenchDrawnTasks, EveryMapFormatGivesReachableDeterministicTasks) {
  const Scratch s;
  const std::string path =
      s.write("bench.yaml", config(drawnSet("ros", kData + "/ros/turtlebot3/map.yaml", 6) +
                                   drawnSet("ppm", kData + "/ompl/thin.ppm", 4) +
                                   drawnSet("text", kData + "/ompl/env2.txt", 4) +
                                   drawnSet("movingai", kData + "/movingai/room-32-32-4.map", 6)));
  const bench::BenchConfig a = bench::readBenchConfig(path, {});
  const bench::BenchConfig b = bench::readBenchConfig(path, {});
  ASSERT_EQ(a.task_sets.size(), 4u);
  const std::size_t counts[] = {6, 4, 4, 6};
  for (std::size_t k = 0; k < 4; ++k) {
    const bench::TaskSet& set = a.task_sets[k];
    SCOPED_TRACE(set.name);
    ASSERT_EQ(set.tasks.size(), counts[k]);
    for (std::size_t i = 0; i < set.tasks.size(); ++i) {
      const bench::BenchTask& t = set.tasks[i];
      ASSERT_TRUE(t.map);
      EXPECT_FALSE(t.map->occupied(t.start));
      EXPECT_FALSE(t.map->occupied(t.goal));
      EXPECT_GE(std::hypot(t.goal.x - t.start.x, t.goal.y - t.start.y), 10.0);
      const auto cells = maps::octileShortestPath(*t.map, t.start, t.goal);
      ASSERT_TRUE(cells.has_value());
      // Map units: turtlebot3's cells are 0.05 m.
      EXPECT_DOUBLE_EQ(t.optimal, *cells * t.map->resolution());
      const bench::BenchTask& u = b.task_sets[k].tasks[i];
      EXPECT_EQ(t.start, u.start);
      EXPECT_EQ(t.goal, u.goal);
      EXPECT_EQ(t.optimal, u.optimal);
    }
  }
  EXPECT_EQ(a.task_sets[0].tasks[0].map->resolution(), 0.05);
  EXPECT_EQ(a.task_sets[0].tasks[0].map_name, "map.yaml");
}

TEST(BenchDrawnTasks, ARunOnAMetreMapReplaysWithTheVerifier) {
  const Scratch s;
  const std::string path =
      s.write("bench.yaml", config(drawnSet("ros", kData + "/ros/turtlebot3/map.yaml", 3)));
  bench::BenchOptions options;
  options.quiet = true;
  const fs::path out = s.dir / "out";
  ASSERT_EQ(bench::runBench(path, out.string(), options), 0);
  const std::string verify =
      std::string(QPLAN_SYSTEM_PYTHON) + " '" + kSrc + "/scripts/verify_bench_paths.py' '" +
      (out / "paths.jsonl.gz").string() + "' --quiet > '" + (s.dir / "verify.txt").string() + "'";
  const int rc = std::system(verify.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream in(s.dir / "verify.txt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Grid A* solves all three; RRTConnect's claims replay too.
  EXPECT_CONTAINS(text, "GridAStar                 3 claimed successes,      3 replay");
}

TEST(BenchDrawnTasks, AScenarioNeedsAMovingAiMap) {
  const Scratch s;
  const std::string path =
      s.write("bench.yaml", config("  ros:\n    map: " + kData +
                                   "/ros/turtlebot3/map.yaml\n    scenario: " + kData +
                                   "/movingai/room-32-32-4-random-1.scen\n"));
  const std::string message = errorOf(path);
  EXPECT_CONTAINS(message, "bench.yaml:");
  EXPECT_CONTAINS(message, "scenario");
  EXPECT_CONTAINS(message, "turtlebot3/map.yaml is a ROS map_server YAML");
  EXPECT_CONTAINS(message, "only MovingAI maps are read with `scenario`");
  EXPECT_CONTAINS(message, "tasks: {count: N, seed: S, min_distance: D}");
}

TEST(BenchDrawnTasks, BadTaskSetsAreConfigErrorsNamingTheKey) {
  const Scratch s;
  const std::string room = kData + "/movingai/room-32-32-4.map";
  EXPECT_CONTAINS(errorOf(s.write("a.yaml", config("  r:\n    map: " + room + "\n"))),
                  "needs `scenario` (a MovingAI .scen for a MovingAI .map) or `tasks:");
  // The generated-task form's integer `tasks` is no drawn-task spec.
  EXPECT_CONTAINS(errorOf(s.write("b.yaml", config("  r:\n    map: " + room + "\n    tasks: 5\n"))),
                  "tasks");
  EXPECT_CONTAINS(errorOf(s.write("c.yaml", config(drawnSet("r", room, 3, ", min_distanse: 2")))),
                  "min_distanse");
  EXPECT_CONTAINS(errorOf(s.write("d.yaml", config(drawnSet("r", room, 0)))), "count");
  // A map whose free cells are all islands: the bounded draw ends, naming
  // the file, the key and the numbers.
  std::string islands = "type octile\nheight 5\nwidth 5\nmap\n";
  for (int r = 0; r < 5; ++r) islands += r % 2 ? "@.@.@\n" : "@@@@@\n";
  const std::string map = s.write("islands.map", islands);
  const std::string message =
      errorOf(s.write("e.yaml", config("  i:\n    map: " + map +
                                       "\n    tasks: {count: 2, seed: 1, min_distance: 0}\n")));
  EXPECT_CONTAINS(message, "e.yaml:");
  EXPECT_CONTAINS(message, "task_sets.i.tasks");
  EXPECT_CONTAINS(message, map + ": drew 0 of 2 tasks in 2000 candidate pairs");
  EXPECT_CONTAINS(message, "4 cells are free");
}
