#pragma once
// `qplan bench`, part 2 of 3: every task set's tasks × every planner under
// ompl::tools::Benchmark, one SimpleSetup per task (R2, a circle robot of
// robot_radius cells, goal region = the goal cell's centre ± 0.49 cells), one
// run per planner, each planner made for the task from its config entry
// (bridge::PlannerEntry::make: the learned ones reuse their loaded policy).
// The results go to a BenchReport.
#include "bench_config.hpp"
#include "bench_report.hpp"

namespace qplan::app {

/// The experiment parameters of every task set's log (also set by `qplan
/// merge` on the merged logs of a sharded bench).
void addBenchExperimentParameters(double robot_radius_cells, bridge::MergedBenchmarkLog& log);

/// Runs `config` into `report` (task set by task set: addTask per task, then
/// endTaskSet); progress on stderr every 50 tasks unless `quiet`. OMPL's
/// global sampler is seeded (with config.seed + 1) when the config is read
/// (readBenchConfig with OmplSeeding::BeforePlanners), before its planner
/// parameter checks construct the first OMPL RNGs.
void runBenchTasks(const BenchConfig& config, BenchReport& report, bool quiet);

}  // namespace qplan::app
