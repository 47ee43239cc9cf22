#pragma once
// `qplan bench`, part 3 of 3: what a run writes into the output folder
// (the summary itself is computed by bench_summary.hpp from the rows)
// (results.csv, paths.jsonl.gz, summary.md, summary.json, <task set>.log and
// bench.db; the formats are listed in bench.hpp and docs/ompl-bridge.md).
// Files are written under temporary names and renamed at finish().
#include <cstddef>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/tools/benchmark/Benchmark.h>
#include <nlohmann/json.hpp>

#include "qplan/bench/bench.hpp"
#include "qplan/bench/bench_config.hpp"
#include "qplan/bench/bench_runner.hpp"
#include "qplan/bench/bench_summary.hpp"
#include "qplan/bridge/bench_planner.hpp"
#include "qplan/bridge/benchmark_log.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"

namespace qplan::bench {

/// The sink of `qplan bench`: the output folder's files.
class BenchReport : public BenchSink {
 public:
  /// Opens the outputs in `out_dir` (which must exist).
  BenchReport(const BenchConfig& config, const std::string& out_dir);

  void beginTaskSet(const TaskSet& set) override;
  /// Writes the task's rows of results.csv and paths.jsonl.gz (and, with
  /// --shard, its line of the experiments file).
  void addTask(const TaskSet& set, std::size_t index,
               const ompl::tools::Benchmark::CompleteExperiment& experiment,
               const std::vector<std::shared_ptr<bridge::BenchPlanner>>& planners) override;
  /// Ends a task set: saves its OMPL log and its summary rows.
  void endTaskSet(const TaskSet& set, const bridge::MergedBenchmarkLog& log) override;
  /// Commits results.csv and paths.jsonl.gz, writes summary.md and
  /// summary.json (with `wall_time_s`) and prints the summary.
  void finish(double wall_time_s);
  /// Planner Arena: converts the logs into bench.db with
  /// options.statistics_script when it exists and checks that its runs
  /// table has one row per run. Returns the exit code (1 on a mismatch).
  int writeDatabase(const BenchOptions& options) const;

 private:
  const BenchConfig& config_;
  std::string out_dir_;
  AtomicOutputFile csv_file_;
  std::ostream& csv_;
  runtime::EpisodeDumpFile dump_;
  BenchSummary summary_;
  /// With --shard: the current task set's experiments, one line per task.
  std::unique_ptr<runtime::EpisodeDumpFile> experiments_;
  std::vector<std::string> logs_;
};

/// Planner Arena: OMPL's ompl_benchmark_statistics.py (options.statistics_script;
/// skipped with a message when it is absent) converts `logs` into
/// out_dir/bench.db, built under a partial name; its runs table must have
/// `expected` rows. Returns 0, or 1 on a mismatch; throws Error when the
/// script fails. Used by a bench run and by `qplan merge`.
int writeBenchDatabase(const std::string& out_dir, const std::vector<std::string>& logs,
                       std::size_t expected, const BenchOptions& options);

}  // namespace qplan::bench
