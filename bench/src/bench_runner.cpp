#include "qplan/bench/bench_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "qplan/bridge/benchmark_log.hpp"
#include "qplan/bridge/ompl_adapters.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace qplan::bench {

namespace {

std::string real(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The run properties the report and the OMPL log read, beyond OMPL's own.
void recordRun(const bridge::BenchPlanner& p, long task, double optimal,
               ot::Benchmark::RunProperties& run) {
  const double length = p.pathLength();
  run["task INTEGER"] = std::to_string(task);
  run["exact INTEGER"] = p.exact() ? "1" : "0";
  run["solve collision checks INTEGER"] = std::to_string(p.checks());
  run["path length REAL"] = real(length);
  run["optimal length REAL"] = real(optimal);
  if (p.exact()) run["length ratio REAL"] = real(length / optimal);
  if (std::isfinite(p.simplifiedLength()))
    run["simplified length REAL"] = real(p.simplifiedLength());
  if (const auto& e = p.executionStats()) {
    run["global plans INTEGER"] = std::to_string(e->global_plans);
    run["replans INTEGER"] = std::to_string(std::max(0, e->global_plans - 1));
    run["global planning time REAL"] = real(e->global_seconds);
    run["execution time REAL"] = real(e->local_seconds);
  }
}

/// One task: every planner once, under one Benchmark.
void runTask(const BenchConfig& config, const TaskSet& set, std::size_t index, double max_time,
             bridge::MergedBenchmarkLog& log, BenchSink& sink) {
  const BenchTask& task = set.tasks[index];
  const GridMap& map = *task.map;
  const double res = map.resolution();
  const auto robot = config.robot_radius > 0.0
                         ? bridge::RobotShape::circle(config.robot_radius * res)
                         : bridge::RobotShape::point();
  const auto world_of = [robot](const GridMap& grid) {
    return bridge::makeSpaceInformation(grid, robot, bridge::SpaceKind::R2);
  };
  // The world the planners execute in: the true one when it differs.
  auto si = world_of(task.true_map ? *task.true_map : map);
  og::SimpleSetup ss(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  const Eigen::Vector2d sc = map.cellCentre(task.start), gc = map.cellCentre(task.goal);
  bridge::poseToState(bridge::SpaceKind::R2, {sc.x(), sc.y(), 0.0}, start.get());
  bridge::poseToState(bridge::SpaceKind::R2, {gc.x(), gc.y(), 0.0}, goal.get());
  ss.setStartAndGoalStates(start, goal, bridge::kGoalToleranceCells * res);
  ot::Benchmark bench(ss, set.name);
  std::vector<std::shared_ptr<bridge::BenchPlanner>> planners;
  for (const std::size_t pi : set.planners) {
    planners.push_back(config.planners[pi].make(si, {task.map, task.true_map, world_of}));
    bench.addPlanner(planners.back());
  }
  const auto task_index = static_cast<long>(task.index);
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
    recordRun(*planner->as<bridge::BenchPlanner>(), task_index, task.optimal, run);
  });
  // Progress sampling every 0.05 s (OMPL's default): a longer period delays
  // the end of every run of a planner with progress properties. OMPL's own
  // simplification is off: it has no time limit and is not timed;
  // BenchPlanner simplifies within its solve when `simplify_time` > 0.
  ot::Benchmark::Request request(max_time, config.max_memory_mb, 1, 0.05, false, false, false);
  bench.benchmark(request);
  const auto& experiment = bench.getRecordedExperimentData();
  log.append(experiment);
  sink.addTask(set, index, experiment, planners);
}

}  // namespace

void addBenchExperimentParameters(double robot_radius_cells, bridge::MergedBenchmarkLog& log) {
  log.addExperimentParameter("robot radius cells", "REAL", std::to_string(robot_radius_cells));
}

void runBenchTasks(const BenchConfig& config, BenchSink& sink, bool quiet) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  // Benchmark's own limit stays above every planner's (BenchPlanner enforces those).
  const double max_time = config.max_time_limit + 1.0;
  // Progress: every 50 tasks, and at least every `progress_every` seconds.
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last = t0;
  for (const TaskSet& set : config.task_sets) {
    bridge::MergedBenchmarkLog log(set.name);
    addBenchExperimentParameters(config.robot_radius, log);
    sink.beginTaskSet(set);
    for (std::size_t ti = 0; ti < set.tasks.size(); ++ti) {
      runTask(config, set, ti, max_time, log, sink);
      const auto now = Clock::now();
      if (!quiet && ((ti + 1) % 50 == 0 ||
                     std::chrono::duration<double>(now - last).count() >= config.progress_every)) {
        std::fprintf(stderr, "bench: %s %zu/%zu tasks (%.0f s)\n", set.name.c_str(), ti + 1,
                     set.tasks.size(), std::chrono::duration<double>(now - t0).count());
        last = now;
      }
    }
    sink.endTaskSet(set, log);
  }
}

}  // namespace qplan::bench
