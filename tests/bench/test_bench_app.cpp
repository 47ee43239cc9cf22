// `qplan bench` (issue #4 §6): a small run of every planner kind on generated
// and MovingAI tasks; its CSV, JSON, OMPL logs, Planner Arena database and
// path dump; and the rejection of bad configs before anything is written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "qplan/bench/bench.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/sha256.hpp"

namespace fs = std::filesystem;
using namespace qplan;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

fs::path scratchDir(const std::string& tag) {
  return fs::temp_directory_path() / ("qplan-bench-" + tag + "-" + std::to_string(getpid()));
}

std::string smallConfig() {
  const std::string stage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  const std::string maps = kSrc + "/tests/data/real_maps/movingai/";
  return "seed: 0\n"
         "robot_radius: 0.25\n"
         "time_limit: 0.5\n"
         "task_sets:\n"
         "  dense:\n"
         "    environment: " +
         kSrc +
         "/configs/qplan/dense.yaml\n"
         "    tasks: 3\n"
         "  room:\n"
         "    map: " +
         maps +
         "room-32-32-4.map\n"
         "    scenario: " +
         maps +
         "room-32-32-4-random-1.scen\n"
         "    rows: 4\n"
         "planners:\n"
         "  GridAStar: {type: grid_astar}\n"
         "  RRTConnect: {type: ompl}\n"
         "  KPIECE1: {type: ompl, time_limit: 0.2}\n"
         "  BPQ:\n"
         "    type: policy\n"
         "    config: " +
         stage +
         "config.yaml\n"
         "    weights: " +
         stage +
         "weights.qpw\n"
         "  Hybrid:\n"
         "    type: hybrid\n"
         // Generous limits: its RRTConnect global plans must not fail because
         // a loaded machine is slow (the success assertion is not about time).
         "    time_limit: 30\n"
         "    global_time: 10\n"
         "    config: " +
         stage +
         "config.yaml\n"
         "    weights: " +
         stage + "weights.qpw\n";
}

fs::path writeConfig(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  const fs::path path = dir / "bench.yaml";
  std::ofstream(path) << text;
  return path;
}

bench::BenchOptions options() {
  bench::BenchOptions o;
  o.quiet = true;
  o.statistics_script = QPLAN_OMPL_BENCHMARK_STATISTICS;
  o.python = QPLAN_SYSTEM_PYTHON;
  return o;
}

int countLines(const fs::path& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

int runCommand(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(BenchApp, WritesEveryOutputAndTheDatabaseConverts) {
  ASSERT_TRUE(fs::exists(QPLAN_OMPL_BENCHMARK_STATISTICS))
      << QPLAN_OMPL_BENCHMARK_STATISTICS << " is missing: run scripts/install-deps.sh";
  const fs::path dir = scratchDir("run");
  fs::remove_all(dir);
  const fs::path config = writeConfig(dir, smallConfig());
  const fs::path out = dir / "out";
  ASSERT_EQ(bench::runBench(config.string(), out.string(), options()), 0);

  // 7 tasks x 5 planners, one CSV row each (plus the header).
  EXPECT_EQ(countLines(out / "results.csv"), 1 + 7 * 5);
  for (const char* f :
       {"summary.md", "summary.json", "dense.log", "room.log", "bench.db", "paths.jsonl.gz"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "results.csv.partial"));

  std::ifstream js(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  const auto& astar = summary["task_sets"]["room"]["planners"]["GridAStar"];
  EXPECT_EQ(astar["runs"], 4);
  EXPECT_EQ(astar["success_rate"], 1.0);
  // A* is the yardstick: its paths have exactly the MovingAI optimal length.
  EXPECT_NEAR(astar["mean_length_ratio"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(summary["task_sets"]["dense"]["tasks"], 3);
  EXPECT_GE(summary["task_sets"]["room"]["planners"]["Hybrid"]["success_rate"].get<double>(), 0.75);

  // The build, with the instruction set of each learned planner's kernels.
  EXPECT_TRUE(summary["build"].contains("git_commit")) << summary["build"].dump();
  for (const char* planner : {"BPQ", "Hybrid"})
    EXPECT_EQ(summary["build"]["kernel_instruction_set"][planner],
              summary["build"]["instruction_set"])
        << summary["build"].dump();
  EXPECT_FALSE(summary["build"]["kernel_instruction_set"].contains("GridAStar"));

  // Every learned planner records the plugin files it loaded, as `qplan
  // train` does: role, name, kind, version, ABI, interface hash, path.
  ASSERT_TRUE(summary.contains("plugins"));
  EXPECT_FALSE(summary["plugins"].contains("GridAStar"));
  for (const char* planner : {"BPQ", "Hybrid"}) {
    const auto& plugins = summary["plugins"][planner];
    ASSERT_EQ(plugins.size(), 2u) << planner;
    EXPECT_EQ(plugins[0]["role"], "environment.sensor");
    EXPECT_EQ(plugins[0]["name"], "ego_patch");
    EXPECT_EQ(plugins[0]["kind"], "sensor");
    EXPECT_EQ(plugins[1]["role"], "policy");
    EXPECT_EQ(plugins[1]["name"], "double_bp_q");
    EXPECT_EQ(plugins[1]["kind"], "policy");
    for (const auto& p : plugins) {
      EXPECT_FALSE(p["version"].get<std::string>().empty()) << p.dump();
      EXPECT_TRUE(fs::exists(p["path"].get<std::string>())) << p.dump();
      EXPECT_FALSE(p["interface_hash"].get<std::string>().empty()) << p.dump();
      EXPECT_GT(p["abi"].get<int>(), 0) << p.dump();
      // The file's SHA-256 when it was loaded (sha256.hpp; the file is unchanged).
      EXPECT_EQ(p["sha256"].get<std::string>(),
                qplan::runtime::sha256OfFile(p["path"].get<std::string>()))
          << p.dump();
    }
  }

  // The database has one run row per (task, planner).
  const std::string count =
      std::string(QPLAN_SYSTEM_PYTHON) +
      " -c \"import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
      "sys.exit(0 if c.execute('SELECT COUNT(*) FROM runs').fetchone()[0]==35 and "
      "c.execute('SELECT COUNT(*) FROM experiments').fetchone()[0]==2 else 1)\" '" +
      (out / "bench.db").string() + "'";
  EXPECT_EQ(runCommand(count), 0);

  // Every claimed success replays from the dump alone.
  const std::string verify = std::string(QPLAN_SYSTEM_PYTHON) + " " + kSrc +
                             "/scripts/verify_bench_paths.py '" +
                             (out / "paths.jsonl.gz").string() + "' > /dev/null";
  EXPECT_EQ(runCommand(verify), 0);
  fs::remove_all(dir);
}

TEST(BenchApp, UnknownObstaclesRunInTheTrueWorldAndEverySuccessReplaysThere) {
  const fs::path dir = scratchDir("unknown");
  fs::remove_all(dir);
  const std::string maps = kSrc + "/tests/data/real_maps/movingai/";
  const fs::path config =
      writeConfig(dir,
                  "task_sets:\n"
                  "  room:\n"
                  "    map: " +
                      maps +
                      "room-32-32-4.map\n"
                      "    scenario: " +
                      maps +
                      "room-32-32-4-random-1.scen\n"
                      "    rows: 12\n"
                      "    new_obstacles: {count: 5, placement: on_path, max_detour: 4, seed: 3}\n"
                      "    planners: [GridAStar, Replanning]\n"
                      "  room-known:\n"
                      "    map: " +
                      maps +
                      "room-32-32-4.map\n"
                      "    scenario: " +
                      maps +
                      "room-32-32-4-random-1.scen\n"
                      "    rows: 12\n"
                      "planners:\n"
                      "  GridAStar: {type: grid_astar}\n"
                      "  Replanning: {type: grid_astar_replanning, sensor_range: 3}\n"
                      "  RRTConnect: {type: ompl, time_limit: 30, simplify_time: 0.05}\n");
  const fs::path out = dir / "out";
  bench::BenchOptions o = options();
  o.statistics_script.clear();  // no bench.db needed here
  ASSERT_EQ(bench::runBench(config.string(), out.string(), o), 0);
  EXPECT_EQ(countLines(out / "results.csv"), 1 + 12 * 2 + 12 * 3);

  std::ifstream js(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  const auto& set = summary["task_sets"]["room"];
  EXPECT_GT(set["mean_new_obstacles"].get<double>(), 2.0);
  EXPECT_FALSE(set["planners"].contains("RRTConnect"));  // not in the set's `planners`
  // Blind grid A* follows the known optimum into the new cells; the
  // re-planning one senses them and always arrives.
  EXPECT_LT(set["planners"]["GridAStar"]["success_rate"].get<double>(), 0.5);
  EXPECT_EQ(set["planners"]["Replanning"]["success_rate"].get<double>(), 1.0);
  EXPECT_GT(set["planners"]["Replanning"]["mean_replans"].get<double>(), 0.0);
  // Without new obstacles it is grid A*: one plan, the optimum.
  const auto& known = summary["task_sets"]["room-known"]["planners"];
  EXPECT_EQ(known["Replanning"]["mean_replans"].get<double>(), 0.0);
  EXPECT_NEAR(known["Replanning"]["mean_length_ratio"].get<double>(), 1.0, 1e-6);
  // simplify_time: the simplified ratio is reported, and no longer.
  EXPECT_LE(known["RRTConnect"]["mean_simplified_length_ratio"].get<double>(),
            known["RRTConnect"]["mean_length_ratio"].get<double>());

  // The dump holds the true world and the new cells; every claimed success
  // replays in it, and a blind run's path stops short of the goal.
  const std::string verify = std::string(QPLAN_SYSTEM_PYTHON) + " " + kSrc +
                             "/scripts/verify_bench_paths.py '" +
                             (out / "paths.jsonl.gz").string() + "' > /dev/null";
  EXPECT_EQ(runCommand(verify), 0);
  const std::string check_dump =
      std::string(QPLAN_SYSTEM_PYTHON) +
      " -c \"import gzip,json,sys\n"
      "runs=[json.loads(l) for l in gzip.open(sys.argv[1],'rt')]\n"
      "obst=[r for r in runs if r['task_set']=='room']\n"
      "ok=all(r['map'][y][x]=='@' for r in obst for x,y in r['new_obstacles'])\n"
      "ok=ok and all('new_obstacles' not in r for r in runs if r['task_set']=='room-known')\n"
      "sys.exit(0 if ok and len(obst)==24 else 1)\" '" +
      (out / "paths.jsonl.gz").string() + "'";
  EXPECT_EQ(runCommand(check_dump), 0);
  fs::remove_all(dir);
}

TEST(BenchApp, VerifierRejectsATamperedPath) {
  // A claimed success whose path crosses a wall must not replay.
  const fs::path dir = scratchDir("tamper");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path dump = dir / "paths.jsonl";
  nlohmann::json run;
  run["task_set"] = "t";
  run["task"] = 0;
  run["planner"] = "Liar";
  run["map"] = {"...", ".@.", "..."};
  run["resolution"] = 1.0;
  run["origin"] = {0.0, 0.0};
  run["robot_radius"] = 0.25;
  run["start"] = {0.5, 1.5};
  run["goal"] = {2.5, 1.5};
  run["goal_tolerance"] = 0.49;
  run["success"] = true;
  run["path"] = {{0.5, 1.5}, {2.5, 1.5}};  // straight through the occupied centre cell
  std::ofstream(dump) << run.dump() << '\n';
  const std::string verify = std::string(QPLAN_SYSTEM_PYTHON) + " " + kSrc +
                             "/scripts/verify_bench_paths.py '" + dump.string() + "' > /dev/null";
  EXPECT_EQ(runCommand(verify), 1);
  run["path"] = {{0.5, 1.5}, {0.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}};  // around it: 0.5 clear
  std::ofstream(dump) << run.dump() << '\n';
  EXPECT_EQ(runCommand(verify), 0);
  fs::remove_all(dir);
}

TEST(BenchApp, RejectsBadConfigsBeforeWritingAnything) {
  const fs::path dir = scratchDir("bad");
  const auto expectError = [&](const std::string& from, const std::string& to,
                               const std::string& needle) {
    fs::remove_all(dir);
    std::string text = smallConfig();
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path config = writeConfig(dir, text);
    const fs::path out = dir / "out";
    try {
      bench::runBench(config.string(), out.string(), options());
      ADD_FAILURE() << "accepted: " << to;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bench.yaml"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out)) << "wrote output for: " << to;
  };
  expectError("type: grid_astar", "type: astar", "type");
  expectError("RRTConnect: {type: ompl}", "RRTConnect: {type: ompl, planner: RRTConect}",
              "RRTConect");
  expectError("    rows: 4\n", "    rows: 4\n    rowz: 2\n", "rowz");
  expectError("    scenario: ", "    scenarioo: ", "scenario");
  expectError("time_limit: 0.5", "time_limit: -1", "time_limit");
  expectError("    type: policy\n", "    type: policy\n    max_steps: 0\n", "max_steps");
  // A weights file that does not load fails before the first query too.
  expectError("weights.qpw\n  Hybrid:", "config.yaml\n  Hybrid:", "weights");
  fs::remove_all(dir);
}

TEST(BenchApp, CliExitsTwoNamingABadPlannerParameter) {
  // A configuration problem is a ConfigError: `qplan` exits 2, names the
  // file and the key on stderr, and writes nothing.
  const fs::path dir = scratchDir("cli");
  fs::remove_all(dir);
  std::string text = smallConfig();
  const std::string from = "  Hybrid:\n    type: hybrid\n";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), from + "    waypoint_spacing: 0\n");
  const fs::path config = writeConfig(dir, text);
  const fs::path out = dir / "out";
  const fs::path err = dir / "stderr.txt";
  const int rc =
      runCommand("'" + std::string(QPLAN_BINARY) + "' bench '" + config.string() + "' --out '" +
                 out.string() + "' --quiet > /dev/null 2> '" + err.string() + "'");
  std::ifstream in(err);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 2) << message;
  EXPECT_NE(message.find("waypoint_spacing"), std::string::npos) << message;
  EXPECT_NE(message.find("bench.yaml"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}
