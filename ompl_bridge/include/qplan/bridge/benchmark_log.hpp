#pragma once
// MergedBenchmarkLog: one OMPL benchmark .log for an experiment over many
// tasks, merging one ompl::tools::Benchmark per task, planner by planner, into
// one experiment in which each planner has runCount runs per task, in task
// order; written by OMPL's own Benchmark::saveResultsToStream, so it is
// exactly the format ompl_benchmark_statistics.py reads. Why it is needed, a
// typical use and the merge rules: docs/ompl-bridge.md, "MergedBenchmarkLog".
//
// Errors: append throws std::invalid_argument, naming the difference, when a
// task cannot be merged (another planner set, other progress properties, maxTime
// or maxMem, a conflicting experiment parameter); a failed append leaves the
// merged experiment unchanged.
//
// Precision: run values are Benchmark's strings, 6 significant digits in OMPL
// 1.5.2. Seeding: constructing one constructs no OMPL object (no ompl::RNG);
// its writer is created at the first append. Not thread safe.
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
