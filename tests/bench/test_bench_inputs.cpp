// `qplan bench` inputs checked while the config is read (issue #20), through
// the qplan binary: OMPL planner parameters against the types OMPL declares,
// the bound of the unknown-obstacle placement, and OMPL's seed set before
// the parameter checks construct the first OMPL RNG. Each bad config exits 2
// naming the file, the entry and the key, with nothing written to --out.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "bench_scratch.hpp"

namespace fs = std::filesystem;
using qplan_test::BenchScratch;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
const std::string kMaps = kSrc + "/tests/data/real_maps/";
const std::string kStage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string readGzip(const fs::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  std::string text;
  if (!f) return text;
  char buf[4096];
  for (int n; (n = gzread(f, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  return text;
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

/// Three scenario rows of the room map and the given planners.
/// Generous time limits: the planners' paths must not depend on the load.
std::string roomBench(const std::string& planners) {
  return "seed: 3\n"
         "time_limit: 30\n"
         "task_sets:\n"
         "  room:\n"
         "    map: " +
         kMaps + "movingai/room-32-32-4.map\n    scenario: " + kMaps +
         "movingai/room-32-32-4-random-1.scen\n"
         "    rows: 3\n"
         "planners:\n" +
         planners;
}

/// Column `index` of every row of a CSV (results.csv quotes no field).
std::vector<std::string> column(const std::string& csv, std::size_t index) {
  std::vector<std::string> out;
  std::istringstream rows(csv);
  for (std::string row; std::getline(rows, row);) {
    std::istringstream fields(row);
    std::string field;
    for (std::size_t i = 0; i <= index && std::getline(fields, field, ','); ++i) {
    }
    out.push_back(field);
  }
  return out;
}

}  // namespace

TEST(BenchInputs, InvalidOmplParametersAreConfigErrorsNamingFileEntryAndKey) {
  // OMPL parses parameter values with std::stod / std::stoul: "abc", ".nan",
  // "1e400" and "" escaped as a raw exception (exit 1), and a negative count
  // wrapped round (PRM then failed with std::bad_alloc).
  const BenchScratch scratch("ompl-params");
  const std::string hybrid = "    type: hybrid\n    config: " + kStage +
                             "config.yaml\n    weights: " + kStage + "weights.qpw\n";
  struct Case {
    std::string planners;
    std::string key;       // the dotted path the message names
    std::string expected;  // what the message says is expected
  };
  const std::vector<Case> cases = {
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: abc}}\n",
       "planners.Fast.params.range", "expected a finite number, got 'abc'"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: .nan}}\n",
       "planners.Fast.params.range", "got '.nan'"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: 1e400}}\n",
       "planners.Fast.params.range", "got '1e400'"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: ''}}\n",
       "planners.Fast.params.range", "got ''"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: 2abc}}\n",
       "planners.Fast.params.range", "got '2abc'"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {intermediate_states: maybe}}\n",
       "planners.Fast.params.intermediate_states", "expected true, false, 1 or 0"},
      {"  Roadmap: {type: ompl, planner: PRM, params: {max_nearest_neighbors: -5}}\n",
       "planners.Roadmap.params.max_nearest_neighbors",
       "(unsigned int): expected a whole number from 0 to 4294967295, got '-5'"},
      {"  Roadmap: {type: ompl, planner: PRM, params: {max_nearest_neighbors: 2.5}}\n",
       "planners.Roadmap.params.max_nearest_neighbors", "got '2.5'"},
      {"  Mixed:\n" + hybrid + "    global_params: {range: .nan}\n",
       "planners.Mixed.global_params.range", "got '.nan'"},
      {"  Mixed:\n" + hybrid + "    global_params: {range: 1e400}\n",
       "planners.Mixed.global_params.range", "got '1e400'"},
      // Within the range OMPL declares, in decimal (issue #20 review).
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: -1}}\n",
       "planners.Fast.params.range", "out of the range OMPL declares for it (\"0.:1.:10000.\""},
      {"  Star: {type: ompl, planner: RRTstar, params: {goal_bias: 2}}\n",
       "planners.Star.params.goal_bias", "(\"0.:.05:1.\": from 0 to 1), got 2"},
      {"  Fast: {type: ompl, planner: RRTConnect, params: {range: 0x10}}\n",
       "planners.Fast.params.range", "not hexadecimal"},
      {"  Mixed:\n" + hybrid + "    global_params: {range: 20000}\n",
       "planners.Mixed.global_params.range", "from 0 to 10000), got 20000"},
  };
  for (const Case& c : cases) {
    const std::string config = scratch.write("bench.yaml", roomBench(c.planners));
    const fs::path out = scratch.dir / "out";
    const BenchRun r = runBench(scratch, config, out);
    EXPECT_EQ(r.exit_code, 2) << c.planners << r.err;
    EXPECT_NE(r.err.find("config error: " + config + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.key + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "run.json")) << c.planners;
    EXPECT_FALSE(fs::exists(out)) << c.planners;
  }
}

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

TEST(BenchInputs, OmplParametersAreCheckedAfterSeedingSoRunsRepeatWithoutAWarning) {
  // Checking `params` builds the planner, whose ompl::RNG drew from OMPL's
  // global seed generator before the bench seeded it: OMPL printed "Random
  // number generation already started" and logged the clock's seed. The seed
  // is now set first: no warning, the log names seed + 1, and two runs give
  // the same paths.
  const BenchScratch scratch("ompl-seed");
  const std::string config = scratch.write(
      "bench.yaml", roomBench("  Fast: {type: ompl, planner: RRTConnect, params: {range: 3}}\n"
                              "  Cells: {type: ompl, planner: KPIECE1}\n"));
  std::vector<std::string> lengths, dumps;
  for (const char* name : {"a", "b"}) {
    const fs::path out = scratch.dir / name;
    const BenchRun r = runBench(scratch, config, out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("Random number generation already started"), std::string::npos) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(readText(out / "room.log").find("\n4 is the random seed\n"), std::string::npos);
    const std::vector<std::string> length = column(readText(out / "results.csv"), 12);
    ASSERT_EQ(length.size(), 7u);  // the header and 3 tasks x 2 planners
    EXPECT_EQ(length[0], "path_length");
    lengths.push_back("");
    for (const auto& l : length) lengths.back() += l + "\n";
    dumps.push_back(readGzip(out / "paths.jsonl.gz"));
    EXPECT_FALSE(dumps.back().empty());
  }
  EXPECT_EQ(lengths[0], lengths[1]);
  EXPECT_EQ(dumps[0], dumps[1]);
}
