#pragma once
// One OMPL benchmark .log for an experiment over many tasks (why one is
// needed: docs/ompl-bridge.md, "MergedBenchmarkLog").
//
// MergedBenchmarkLog collects the CompleteExperiments of one
// ompl::tools::Benchmark per task, planner by planner, into one experiment in
// which each planner has runCount runs per task, in task order. The file is
// written by OMPL's own Benchmark::saveResultsToStream, so it is exactly the
// format ompl_benchmark_statistics.py reads (one row in its experiments
// table, one row per run in runs, custom run properties such as a
// PostRunEvent's "collision checks INTEGER" as columns).
//
// Typical use:
//
//   MergedBenchmarkLog log("dense-21x21");
//   for (const Task& task : tasks) {
//     ompl::geometric::SimpleSetup ss = ...;          // this task's problem
//     ompl::tools::Benchmark b(ss, "dense-21x21");
//     b.addPlanner(...);                               // the same planners
//     b.benchmark(request);
//     log.append(b.getRecordedExperimentData());
//   }
//   log.saveResultsToFile("dense-21x21.log");
//
// How the merged experiment is formed (task = one appended experiment):
// - planners: matched by name (unique within a task; OMPL names them
//   "geometric_<planner name>"). The first task fixes the planner set and
//   order; every later task must have the same set of names (in any order)
//   and, per planner, the same progress property names, or append throws
//   std::invalid_argument naming the difference. Run property names may
//   differ between tasks: OMPL's writer lists their union and leaves a run's
//   missing values empty (NULL in the database);
// - runs and progress data: appended, so a planner's run k*runCount + j is
//   task k's run j;
// - runCount: the sum of the tasks' runCount (the log's "runs per planner",
//   which equals every planner's number of runs when each task ran each
//   planner runCount times, as Benchmark does);
// - totalDuration: the sum; startTime, host, cpuInfo, seed: the first task's;
// - maxTime, maxMem: must be equal in every task (std::invalid_argument);
// - setupInfo: the first task's, headed by a line saying it is task 1 of N;
// - a planner's common properties (its parameters): equal values are kept;
//   a parameter whose value differs between tasks (e.g. RRTConnect's range,
//   set from each map's extent) is written as its distinct values in task
//   order joined by " | ";
// - experiment parameters: those set on the MergedBenchmarkLog itself
//   (addExperimentParameter) plus the tasks'; a task parameter whose value
//   differs from an earlier one is std::invalid_argument (per-task values
//   belong in run properties). The parameter "tasks INTEGER" (the number of
//   appended tasks) is maintained by append.
// A failed append leaves the merged experiment unchanged.
//
// Precision: the run values are Benchmark's own strings, and OMPL 1.5.2
// formats them with 6 significant digits (a 19.8284271 solution length is
// written as 19.8284). Record a full-precision value in a PostRunEvent
// property when a ratio needs more.
//
// Seeding: constructing a MergedBenchmarkLog constructs no OMPL object (so no
// ompl::RNG, and OMPL's global seed is not fixed by it); its OMPL writer is
// created at the first append. Why: docs/ompl-bridge.md, "MergedBenchmarkLog".
#include <cstddef>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ompl/tools/benchmark/Benchmark.h>

namespace qplan::bridge {

namespace detail {
class BenchmarkLogWriter;  // benchmark_log.cpp
}

class MergedBenchmarkLog {
 public:
  using CompleteExperiment = ompl::tools::Benchmark::CompleteExperiment;

  explicit MergedBenchmarkLog(std::string experiment_name);
  ~MergedBenchmarkLog();
  MergedBenchmarkLog(MergedBenchmarkLog&&) noexcept;
  MergedBenchmarkLog& operator=(MergedBenchmarkLog&&) noexcept;

  /// As Benchmark::addExperimentParameter: `type` is typically "BOOLEAN",
  /// "INTEGER" or "REAL"; stored as "name type" = value. Overrides a value an
  /// earlier task set. "tasks INTEGER" is reserved (std::invalid_argument).
  void addExperimentParameter(const std::string& name, const std::string& type,
                              const std::string& value);

  /// Merges one task's experiment (Benchmark::getRecordedExperimentData()
  /// after benchmark()). Throws std::invalid_argument when it cannot be
  /// merged (see above); the merged data is then unchanged.
  void append(const CompleteExperiment& task_experiment);

  /// Number of tasks appended so far.
  std::size_t taskCount() const { return tasks_; }
  const std::string& experimentName() const { return name_; }

  /// The merged experiment, as it will be written (an empty experiment with
  /// this name and the parameters before the first append).
  const CompleteExperiment& experiment() const;

  /// OMPL's Benchmark::saveResultsToStream on the merged experiment; false
  /// (and nothing written) before the first append or on a bad stream.
  bool saveResultsToStream(std::ostream& out) const;
  /// The same into `path`, atomically (qplan/file_io.hpp): false, with
  /// `path` untouched, when it cannot be written.
  bool saveResultsToFile(const std::string& path) const;

 private:
  std::string name_;
  std::map<std::string, std::string> parameters_;       // set on the log itself
  std::unique_ptr<detail::BenchmarkLogWriter> writer_;  // from the first append
  CompleteExperiment empty_;                            // before it
  // Per planner and common property: distinct values in task order.
  std::map<std::string, std::map<std::string, std::vector<std::string>>> common_values_;
  std::string first_setup_info_;
  std::size_t tasks_ = 0;
};

}  // namespace qplan::bridge
