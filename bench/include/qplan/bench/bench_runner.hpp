#pragma once
// `qplan bench`, part 2 of 3: every task set's tasks × every planner under
// ompl::tools::Benchmark, one SimpleSetup per task (R2, a circle robot of
// robot_radius cells, goal region = the goal cell's centre ± bridge::kGoalToleranceCells), one
// run per planner, each planner made for the task from its config entry
// (bridge::PlannerEntry::make: the learned ones reuse their loaded policy).
// The results go to a BenchSink: a BenchReport (the output folder,
// bench_report.hpp) or the caller's own.
#include <cstddef>
#include <memory>
#include <vector>

#include <ompl/tools/benchmark/Benchmark.h>

#include "qplan/bench/bench_config.hpp"
#include "qplan/bridge/bench_planner.hpp"
#include "qplan/bridge/benchmark_log.hpp"

namespace qplan::bench {

/// What runBenchTasks gives, task set by task set: beginTaskSet, then
/// addTask per task in order, then endTaskSet.
class BenchSink {
 public:
  virtual ~BenchSink() = default;
  /// Starts a task set (before its first addTask).
  virtual void beginTaskSet(const TaskSet& set) = 0;
  /// One task's runs (`set.tasks[index]`): the Benchmark's recorded
  /// experiment and the task's planners, in config order, after their runs.
  virtual void addTask(const TaskSet& set, std::size_t index,
                       const ompl::tools::Benchmark::CompleteExperiment& experiment,
                       const std::vector<std::shared_ptr<bridge::BenchPlanner>>& planners) = 0;
  /// Ends a task set; `log` holds its experiments, one per task.
  virtual void endTaskSet(const TaskSet& set, const bridge::MergedBenchmarkLog& log) = 0;
};

/// The experiment parameters of every task set's log (also set by `qplan
/// merge` on the merged logs of a sharded bench).
void addBenchExperimentParameters(double robot_radius_cells, bridge::MergedBenchmarkLog& log);

/// Runs `config` into `sink` (task set by task set: addTask per task, then
/// endTaskSet); progress on stderr every 50 tasks unless `quiet`. OMPL's
/// global sampler is seeded (with config.seed + 1) when the config is read
/// (readBenchConfig with OmplSeeding::BeforePlanners), before its planner
/// parameter checks construct the first OMPL RNGs.
void runBenchTasks(const BenchConfig& config, BenchSink& sink, bool quiet);

}  // namespace qplan::bench
