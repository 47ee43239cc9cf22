// MergedBenchmarkLog: one OMPL benchmark .log over several tasks, read back by
// OMPL's own ompl_benchmark_statistics.py (scripts/fetch-ompl-tools.sh) into
// its sqlite database.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "qplan/bridge/benchmark_log.hpp"
#include "qplan/bridge/fcl_world.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"
#include "qplan/temp_dir.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
namespace fs = std::filesystem;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kStatisticsScript = QPLAN_OMPL_BENCHMARK_STATISTICS;
const std::string kPython = QPLAN_SYSTEM_PYTHON;

// OMPL's RNG seed is global and must be set before any RNG exists.
const bool kOmplQuiet = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(20240612);
  return true;
}();

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs a shell command with stdout and stderr into `log`; its exit status.
int run(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " > '" + log + "' 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// One result line per query from the statistics database.
std::vector<std::string> query(const TempDir& dir, const std::string& db,
                               const std::vector<std::string>& sql) {
  const std::string script = dir.file("query.py");
  {
    std::ofstream out(script);
    out << "import sqlite3, sys\n"
           "c = sqlite3.connect(sys.argv[1])\n"
           "for q in sys.argv[2:]:\n"
           "    print('|'.join(','.join(str(v) for v in row) for row in c.execute(q)))\n";
  }
  std::string command = "'" + kPython + "' '" + script + "' '" + db + "'";
  for (const auto& q : sql) command += " \"" + q + "\"";
  const std::string out = dir.file("query.out");
  EXPECT_EQ(run(command, out), 0) << command << "\n" << readFile(out);
  std::vector<std::string> lines;
  std::istringstream in(readFile(out));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  EXPECT_EQ(lines.size(), sql.size()) << readFile(out);
  lines.resize(sql.size());
  return lines;
}

// A seeded 21x21 task: map with ~20% obstacles, start and goal free, at least
// 10 cells apart and connected under CornerCutting::Forbid.
struct Task {
  std::shared_ptr<GridMap> map;
  GridCell start, goal;
  double octile = 0.0;
};

Task makeTask(std::uint64_t seed) {
  Rng rng(seed);
  for (;;) {
    auto map = std::make_shared<GridMap>(21, 21);
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 21; ++x) map->setOccupied(x, y, rng.bernoulli(0.2));
    const GridCell s{rng.uniformInt(0, 20), rng.uniformInt(0, 20)};
    const GridCell g{rng.uniformInt(0, 20), rng.uniformInt(0, 20)};
    if (std::abs(s.x - g.x) + std::abs(s.y - g.y) < 10) continue;
    const auto d = maps::octileShortestPath(*map, s, g);
    if (d) return {map, s, g, *d};
  }
}

constexpr unsigned kRunCount = 2;
constexpr int kTasks = 3;

// Benchmarks RRTConnect and GridAStar on `task`; the PostRunEvent records the
// SpaceInformation's collision checks of each run.
ot::Benchmark::CompleteExperiment benchmarkTask(const Task& task) {
  auto si = makeSpaceInformation(*task.map, RobotShape::circle(0.25), SpaceKind::R2);
  og::SimpleSetup ss(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  const Eigen::Vector2d s = task.map->cellCentre(task.start), g = task.map->cellCentre(task.goal);
  poseToState(SpaceKind::R2, {s.x(), s.y(), 0.0}, start.get());
  poseToState(SpaceKind::R2, {g.x(), g.y(), 0.0}, goal.get());
  ss.setStartAndGoalStates(start, goal, 1e-6);

  ot::Benchmark b(ss, "dense-21x21");
  b.addPlanner(std::make_shared<og::RRTConnect>(si));
  b.addPlanner(std::make_shared<GridAStarPlanner>(si, task.map, CornerCutting::Forbid));
  b.setPreRunEvent([si](const ob::PlannerPtr&) { resetCollisionChecks(*si); });
  b.setPostRunEvent([si](const ob::PlannerPtr&, ot::Benchmark::RunProperties& run) {
    run["collision checks INTEGER"] = std::to_string(collisionChecks(*si));
  });
  ot::Benchmark::Request req(/*maxTime=*/2.0, /*maxMem=*/4096.0, kRunCount,
                             /*timeBetweenUpdates=*/0.05, /*displayProgress=*/false,
                             /*saveConsoleOutput=*/false, /*simplify=*/true);
  b.benchmark(req);
  return b.getRecordedExperimentData();
}

}  // namespace

TEST(MergedBenchmarkLog, ThreeTasksIntoOneExperimentReadByOmplStatistics) {
  if (!fs::exists(kStatisticsScript))
    FAIL() << "OMPL's ompl_benchmark_statistics.py is missing at " << kStatisticsScript
           << "; run scripts/install-deps.sh (or scripts/fetch-ompl-tools.sh) and re-run cmake "
              "if QPLAN_TOOLS_DIR changed";
  const TempDir dir("qplan_test_benchmark_log");

  MergedBenchmarkLog log("dense-21x21");
  log.addExperimentParameter("map size", "INTEGER", "21");
  std::vector<Task> tasks;
  std::vector<ot::Benchmark::CompleteExperiment> experiments;
  for (int t = 0; t < kTasks; ++t) {
    tasks.push_back(makeTask(100 + t));
    experiments.push_back(benchmarkTask(tasks.back()));
    log.append(experiments.back());
  }
  EXPECT_EQ(log.taskCount(), 3u);

  const auto& merged = log.experiment();
  EXPECT_EQ(merged.name, "dense-21x21");
  EXPECT_EQ(merged.runCount, kTasks * kRunCount);
  EXPECT_EQ(merged.maxTime, 2.0);
  double total = 0.0;
  for (const auto& e : experiments) total += e.totalDuration;
  EXPECT_DOUBLE_EQ(merged.totalDuration, total);
  ASSERT_EQ(merged.planners.size(), 2u);
  for (const auto& p : merged.planners) {
    SCOPED_TRACE(p.name);
    ASSERT_EQ(p.runs.size(), kTasks * kRunCount);
  }
  // GridAStar reports progress ("expansions INTEGER"): one series per run (OMPL
  // 1.5.2's RRTConnect reports none).
  EXPECT_EQ(merged.planners[1].runsProgressData.size(), kTasks * kRunCount);
  EXPECT_EQ(merged.planners[1].progressPropertyNames,
            (std::vector<std::string>{"expansions INTEGER", "time REAL"}));
  // GridAStar's runs: task t's runs are t*kRunCount.., each the octile optimum.
  const auto& astar = merged.planners[1];
  ASSERT_EQ(astar.name, "geometric_GridAStar");
  for (int t = 0; t < kTasks; ++t)
    for (unsigned j = 0; j < kRunCount; ++j) {
      const auto& r = astar.runs[t * kRunCount + j];
      EXPECT_EQ(r.at("solved BOOLEAN"), "1");
      // OMPL writes run properties with 6 significant digits.
      EXPECT_NEAR(std::stod(r.at("solution length REAL")), tasks[t].octile, 1e-5 * tasks[t].octile);
    }

  const std::string log_path = dir.file("dense-21x21.log");
  const std::string db = dir.file("dense-21x21.db");
  ASSERT_TRUE(log.saveResultsToFile(log_path));
  const std::string out = dir.file("statistics.out");
  const std::string command =
      "'" + kPython + "' '" + kStatisticsScript + "' '" + log_path + "' -d '" + db + "'";
  ASSERT_EQ(run(command, out), 0) << command << "\n" << readFile(out);

  const auto rows =
      query(dir, db,
            {"SELECT COUNT(*) FROM experiments", "SELECT COUNT(*) FROM runs",
             "SELECT name, runcount, tasks, mapsize FROM experiments",
             "SELECT plannerConfigs.name, COUNT(*) FROM runs JOIN plannerConfigs ON "
             "runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name ORDER BY "
             "plannerConfigs.name",
             "SELECT collision_checks FROM runs ORDER BY id",
             "SELECT COUNT(*) FROM runs WHERE solved = 1"});
  EXPECT_EQ(rows[0], "1");
  EXPECT_EQ(rows[1], std::to_string(2 * kTasks * kRunCount));  // planners x tasks x runCount
  EXPECT_EQ(rows[2], "dense-21x21,6,3,21");
  EXPECT_EQ(rows[3], "geometric_GridAStar,6|geometric_RRTConnect,6");
  // The PostRunEvent's property, run by run in log order (planner by planner).
  std::string expected_checks;
  for (const auto& p : merged.planners)
    for (const auto& r : p.runs)
      expected_checks += (expected_checks.empty() ? "" : "|") + r.at("collision checks INTEGER");
  EXPECT_EQ(rows[4], expected_checks);
  EXPECT_EQ(rows[5], std::to_string(2 * kTasks * kRunCount));
  // RRTConnect runs consult the validity checker.
  EXPECT_NE(merged.planners[0].runs[0].at("collision checks INTEGER"), "0");
  std::printf("collision checks per run: %s\n", rows[4].c_str());
}

namespace {

ot::Benchmark::PlannerExperiment plannerExperiment(const std::string& name, int runs,
                                                   const std::string& range) {
  ot::Benchmark::PlannerExperiment p;
  p.name = name;
  for (int i = 0; i < runs; ++i) p.runs.push_back({{"time REAL", std::to_string(0.1 * i)}});
  p.common["range"] = range;
  return p;
}

ot::Benchmark::CompleteExperiment experiment(std::vector<ot::Benchmark::PlannerExperiment> planners,
                                             double max_time = 1.0) {
  ot::Benchmark::CompleteExperiment e;
  e.name = "task";
  e.planners = std::move(planners);
  e.maxTime = max_time;
  e.maxMem = 100.0;
  e.runCount = 1;
  e.totalDuration = 0.5;
  e.seed = 1;
  e.startTime = ompl::time::now();
  return e;
}

}  // namespace

TEST(MergedBenchmarkLog, MatchesPlannersByNameAndRejectsMismatches) {
  MergedBenchmarkLog log("merged");
  EXPECT_FALSE(log.saveResultsToStream(std::cout));  // nothing appended yet
  EXPECT_EQ(log.experiment().name, "merged");
  EXPECT_TRUE(log.experiment().planners.empty());
  log.append(experiment({plannerExperiment("a", 1, "1"), plannerExperiment("b", 1, "2")}));
  // Same set, other order: matched by name.
  log.append(experiment({plannerExperiment("b", 1, "2"), plannerExperiment("a", 1, "3")}));
  const auto& e = log.experiment();
  EXPECT_EQ(e.name, "merged");
  EXPECT_EQ(e.runCount, 2u);
  EXPECT_DOUBLE_EQ(e.totalDuration, 1.0);
  ASSERT_EQ(e.planners.size(), 2u);
  EXPECT_EQ(e.planners[0].name, "a");
  EXPECT_EQ(e.planners[0].runs.size(), 2u);
  EXPECT_EQ(e.planners[0].common.at("range"), "1 | 3");  // differed between tasks
  EXPECT_EQ(e.planners[1].common.at("range"), "2");
  EXPECT_EQ(e.parameters.at("tasks INTEGER"), "2");

  const auto expectInvalid = [&log](const ot::Benchmark::CompleteExperiment& task,
                                    const std::string& needle) {
    try {
      log.append(task);
      ADD_FAILURE() << "expected std::invalid_argument mentioning '" << needle << "'";
    } catch (const std::invalid_argument& ex) {
      EXPECT_NE(std::string(ex.what()).find(needle), std::string::npos) << ex.what();
    }
  };
  expectInvalid(experiment({plannerExperiment("a", 1, "1")}), "planner set differs");
  expectInvalid(experiment({plannerExperiment("a", 1, "1"), plannerExperiment("c", 1, "1")}),
                "planner set differs");
  expectInvalid(experiment({plannerExperiment("a", 1, "1"), plannerExperiment("b", 1, "2")}, 5.0),
                "maxTime");
  expectInvalid(experiment({plannerExperiment("a", 1, "1"), plannerExperiment("a", 1, "2")}),
                "unique");
  // Failed appends changed nothing.
  EXPECT_EQ(log.taskCount(), 2u);
  EXPECT_EQ(e.planners[0].runs.size(), 2u);
  EXPECT_EQ(e.runCount, 2u);

  std::ostringstream text;
  ASSERT_TRUE(log.saveResultsToStream(text));
  EXPECT_NE(text.str().find("Experiment merged\n"), std::string::npos);
  EXPECT_NE(text.str().find("2 runs per planner\n"), std::string::npos);
  EXPECT_NE(text.str().find("tasks INTEGER = 2\n"), std::string::npos);

  EXPECT_THROW(log.addExperimentParameter("tasks", "INTEGER", "9"), std::invalid_argument);
  // Experiment parameters: equal values merge, a differing one is rejected.
  auto with_parameter =
      experiment({plannerExperiment("a", 1, "1"), plannerExperiment("b", 1, "2")});
  with_parameter.parameters["density REAL"] = "0.2";
  log.append(with_parameter);
  EXPECT_EQ(log.taskCount(), 3u);
  EXPECT_EQ(e.parameters.at("density REAL"), "0.2");
  EXPECT_EQ(e.parameters.at("tasks INTEGER"), "3");
  with_parameter.parameters["density REAL"] = "0.3";
  expectInvalid(with_parameter, "density REAL");
  EXPECT_EQ(log.taskCount(), 3u);
}
