// Issue #20 for `qplan bench` and `qplan plan` (docs/reliability.md, "Names
// are not paths", "Outputs never follow a planted link"): a task set or
// planner name that is not a file name is a ConfigError naming the file, line
// and key before anything exists; a link planted under a partial name is
// never written through.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "qplan/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
const std::string kMaps = kSrc + "/tests/data/real_maps/movingai/";

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct QplanRun {
  int code = -1;
  std::string err;
};

/// Runs qplan with `args` (already quoted as needed), stdout discarded.
QplanRun qplan(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const int rc = std::system(("timeout 120 " + quote(QPLAN_BINARY) + " " + args + " >/dev/null 2>" +
                              quote(err.string()) + " </dev/null")
                                 .c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readText(err)};
}

/// A two-row bench of grid A* on the room map; `set` and `planner` as written.
std::string benchYaml(const std::string& set, const std::string& planner) {
  return "seed: 0\nrobot_radius: 0.25\ntime_limit: 0.5\ntask_sets:\n  '" + set +
         "':\n    map: " + kMaps + "room-32-32-4.map\n    scenario: " + kMaps +
         "room-32-32-4-random-1.scen\n    rows: 2\nplanners:\n  '" + planner +
         "': {type: grid_astar}\n";
}

class BenchPaths : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "work"); }
  std::string writeBench(const std::string& text) {
    const fs::path p = dir_ / "work" / "bench.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  const qplan::TempDir tmp_{"qplan-bench-paths"};
  const fs::path dir_ = tmp_.path();
};

TEST_F(BenchPaths, TaskSetAndPlannerNamesThatAreNotFileNamesAreConfigErrorsBeforeWriting) {
  const fs::path out = dir_ / "work" / "out";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"../x", "GridAStar"},  {"../../../x", "GridAStar"}, {"a/b", "GridAStar"},
      {"a,b", "GridAStar"},   {"..", "GridAStar"},         {std::string(300, 't'), "GridAStar"},
      {"room", "Grid,AStar"}, {"room", "../GridAStar"},    {"room", std::string(101, 'p')}};
  for (const auto& [set, planner] : cases) {
    const std::string config = writeBench(benchYaml(set, planner));
    const QplanRun r =
        qplan(dir_, "bench " + quote(config) + " --out " + quote(out.string()) + " --quiet");
    EXPECT_EQ(r.code, 2) << set << " / " << planner << "\n" << r.err;
    // file:line of the offending key, and what the rule is.
    // The file and line of the entry, and its key path (planners are read
    // first: a bad planner name is reported even with a bad set name).
    const bool bad_planner = planner != "GridAStar";
    const std::string line = bad_planner ? ":10:" : ":6:";
    EXPECT_NE(r.err.find(config + line), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad_planner ? "planners." + planner.substr(0, 20)
                                     : "task_sets." + set.substr(0, 20)),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(planner != "GridAStar" ? "a planner name" : "a task set name"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("A-Z a-z 0-9 . _ + -"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "wrote --out for " << set << " / " << planner;
    EXPECT_FALSE(fs::exists(dir_ / "work" / "x.log"));
    EXPECT_FALSE(fs::exists(dir_ / "x.log"));
  }
  // The listing beside --out holds only what the test wrote.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / "work")) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"bench.yaml"});
}

TEST_F(BenchPaths, PartialNamesPlantedAsLinksAreNeverWrittenThrough) {
  const fs::path out = dir_ / "work" / "out";
  const std::string outside = (dir_ / "precious.txt").string();
  std::ofstream(outside) << "precious\n";
  const std::string config = writeBench(benchYaml("room", "GridAStar"));
  const std::string args = "bench " + quote(config) + " --out " + quote(out.string()) + " --quiet";
  ASSERT_EQ(qplan(dir_, args).code, 0);
  // A bench re-run into its own folder rewrites each output through its
  // partial name: a link planted there is refused (exit 1, naming it).
  for (const std::string& name : std::vector<std::string>{
           "results.csv", "summary.json", "summary.md", "room.log", "paths.jsonl.gz", "run.json"}) {
    const fs::path link = out / (name + ".partial");
    fs::create_symlink(outside, link);
    const QplanRun r = qplan(dir_, args);
    EXPECT_EQ(r.code, 1) << name << "\n" << r.err;
    EXPECT_NE(r.err.find(link.string() + " is a symbolic link"), std::string::npos) << r.err;
    EXPECT_EQ(readText(outside), "precious\n") << "written through " << link;
    fs::remove(link);
  }
  ASSERT_EQ(qplan(dir_, args).code, 0) << "the folder is usable again once the link is gone";
}

TEST_F(BenchPaths, APlanWhosePartialFileIsALinkRefusesToWriteThroughIt) {
  const fs::path out = dir_ / "work" / "plan";
  const std::string outside = (dir_ / "precious.txt").string();
  std::ofstream(outside) << "precious\n";
  const std::string args = "plan " + quote(kMaps + "room-32-32-4.map") +
                           " --start 1.5,1.5 --goal 3.5,1.5 --planner grid_astar --out " +
                           quote(out.string());
  ASSERT_EQ(qplan(dir_, args).code, 0);
  fs::create_symlink(outside, out / "path.json.partial");
  const QplanRun r = qplan(dir_, args + " --overwrite");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find((out / "path.json.partial").string() + " is a symbolic link"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(readText(outside), "precious\n");
}

TEST_F(BenchPaths, PlanReadsBenchConfigPlannerNamesByTheSameRule) {
  const std::string config = writeBench(benchYaml("room", "../x"));
  const QplanRun r =
      qplan(dir_, "plan " + quote(kMaps + "room-32-32-4.map") +
                      " --start 1.5,1.5 --goal 3.5,1.5 --bench-config " + quote(config) +
                      " --planner ../x --out " + quote((dir_ / "work" / "plan").string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(config + ":10:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a planner name"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "work" / "plan"));
}

}  // namespace
