// Hybrid mode (issue #4 §4, examples/hybrid_mode.hpp): RRTConnect on the known
// map, new obstacle cells on its optimal path, and the learned local policy
// driving between the waypoints on the true world.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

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

#ifdef QPLAN_EXAMPLE_HYBRID
namespace {

struct ExampleRun {
  int exit_code = -1;
  std::string err;
};

// Runs the example with a time limit: the reproducers of issue #10 hung.
ExampleRun runExample(const std::string& args) {
  const std::string err = std::filesystem::temp_directory_path() /
                          ("qplan_hybrid_example_" + std::to_string(getpid()) + ".err");
  const std::string cmd = "timeout 60 '" + std::string(QPLAN_EXAMPLE_HYBRID) + "' " + args +
                          " >/dev/null 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  ExampleRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(err);
  return r;
}

}  // namespace

// Issue #10: `--new-obstacles 3000000000` ran with -1294967296 obstacles,
// `--rows 4294967297` ran 1 row, `--spacing 1e400` was infinity and
// `--spacing 1e-300` allocated 2 GB; `--new-obstacles 20000` failed with exit
// 1 once the placement took at most 10000. Each is now a usage error (exit 2)
// naming the argument and its range.
TEST(HybridExampleCli, OutOfRangeArgumentsAreUsageErrors) {
  const std::string map = QPLAN_SHARED_DATA_DIR "/movingai/room-32-32-4.map";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--new-obstacles 3000000000", "--new-obstacles 3000000000: expected a whole number"},
      {"--new-obstacles -1", "--new-obstacles -1: expected a whole number"},
      {"--new-obstacles 10001", "--new-obstacles 10001: expected a whole number in [0, 10000]"},
      {"--rows 4294967297", "--rows 4294967297: expected a whole number in [1, 1000000]"},
      {"--rows 0", "--rows 0: expected a whole number in [1, 1000000]"},
      {"--rows 3x", "--rows 3x"},
      {"--spacing 1e400", "--spacing 1e400: expected a number of cells in [1, 10000]"},
      {"--spacing 1e-300", "--spacing 1e-300: expected a number of cells in [1, 10000]"},
      {"--spacing nan", "--spacing nan"},
      {"--spacing", "--spacing: expected a value"},
      {"--frobnicate", "unknown option --frobnicate"},
  };
  for (const auto& [args, message] : cases) {
    const ExampleRun r = runExample("'" + map + "' " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  }
}

// Issue #11: a map of another format is refused saying that only MovingAI
// maps are read here, not with the MovingAI loader's "type octile".
TEST(HybridExampleCli, AMapOfAnotherFormatSaysOnlyMovingAiMapsAreRead) {
  const ExampleRun r = runExample("'" QPLAN_SHARED_DATA_DIR "/ros/turtlebot3/map.yaml'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("map.yaml is a ROS map_server YAML; this example reads only MovingAI maps"),
            std::string::npos)
      << r.err;
}

// Issue #10: with no scenario, on a map without two connected free cells
// (all blocked, or 1x1), drawing 100 random tasks never ended.
TEST(HybridExampleCli, MapWithoutTwoConnectedFreeCellsFailsNamingTheMap) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("qplan_hybrid_maps_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, int w, int h, const std::string& rows) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << "type octile\nheight " << h << "\nwidth " << w << "\nmap\n" << rows;
    return path;
  };
  const std::vector<std::string> maps = {
      write("one_cell.map", 1, 1, ".\n"),
      write("all_blocked.map", 4, 3, "@@@@\n@@@@\n@@@@\n"),
      write("isolated.map", 3, 3, ".@.\n@@@\n.@.\n"),
  };
  for (const auto& map : maps) {
    const ExampleRun r = runExample("'" + map + "'");
    EXPECT_EQ(r.exit_code, 1) << map << "\n" << r.err;
    EXPECT_NE(r.err.find(map + ": no 100 random start/goal pairs"), std::string::npos) << r.err;
  }
  std::filesystem::remove_all(dir);
}
#endif
