// `qplan bench` inputs checked while the config is read (issue #20), through
// the qplan binary: the bound of the unknown-obstacle placement. Each bad
// config exits 2 naming the file, the entry and the key, with nothing written
// to --out.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "bench_scratch.hpp"

namespace fs = std::filesystem;
using qplan_test::BenchScratch;

namespace {

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct BenchRun {
  int exit_code = -1;
  std::string err;
};

BenchRun runBench(const BenchScratch& scratch, const std::string& config, const fs::path& out) {
  const fs::path err = scratch.dir / "stderr.txt";
  const int rc = std::system(("'" + std::string(QPLAN_BINARY) + "' bench '" + config + "' --out '" +
                              out.string() + "' --quiet > /dev/null 2> '" + err.string() + "'")
                                 .c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readText(err)};
}

}  // namespace

TEST(BenchInputs, NewObstaclesBeyondThePlacementBoundAreAConfigErrorNamingTheKey) {
  // A 1000x100 map whose only free cells are one corridor: every cell drawn
  // on the path would cut it, so each costs a search and is refused. The
  // placement's bound of searches (5*10^7 / 100000 cells = 500) ends it
  // before the corridor's ~1000 candidates run out: a config error at
  // `new_obstacles.count`, before anything is written (it was a search per
  // candidate, unbounded).
  const BenchScratch scratch("placement-bound");
  std::string map = "type octile\nheight 100\nwidth 1000\nmap\n";
  for (int y = 0; y < 100; ++y) map += std::string(1000, y == 50 ? '.' : '@') + "\n";
  const std::string map_path = scratch.write("corridor.map", map);
  const std::string config =
      scratch.write("bench.yaml",
                    "task_sets:\n"
                    "  corridor:\n"
                    "    map: " +
                        map_path +
                        "\n"
                        "    tasks: {count: 1, seed: 0, min_distance: 600}\n"
                        "    new_obstacles: {count: 10, placement: on_path, max_detour: none}\n"
                        "planners:\n"
                        "  GridAStar: {type: grid_astar}\n");
  const fs::path out = scratch.dir / "out";
  const BenchRun r = runBench(scratch, config, out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("config error: " + config + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("task_sets.corridor.new_obstacles.count: task 0 (corridor.map): placed 0 "
                       "of 10 cells before the bound of 500 shortest-path searches"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out)) << r.err;
}
