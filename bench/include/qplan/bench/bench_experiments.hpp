#pragma once
// `qplan bench --shard i/N`'s <task set>.experiments.jsonl.gz: one JSON line
// per task, holding the task's index and the
// ompl::tools::Benchmark::CompleteExperiment it recorded, losslessly (every
// run and progress property as OMPL's own string). `qplan merge` reads the
// shards' lines back, orders them by task and appends them to one
// bridge::MergedBenchmarkLog, so the merged <task set>.log is the log a
// single-process run writes, timings, host and start time aside
// (docs/scale-out.md, "The job model").
#include <cstddef>
#include <string>
#include <vector>

#include <ompl/tools/benchmark/Benchmark.h>
#include <nlohmann/json.hpp>

namespace qplan::bench {

struct TaskExperiment {
  std::size_t task = 0;  ///< the task's index in its task set (as in results.csv)
  ompl::tools::Benchmark::CompleteExperiment experiment;
};

/// One line of an experiments file (no trailing newline).
nlohmann::json toJson(const TaskExperiment& e);
/// Parses one line; throws FileFormatError naming `where` (file:line) and the key.
TaskExperiment taskExperimentFromJson(const nlohmann::json& j, const std::string& where);

/// The file name of a task set's experiments in a bench output folder.
std::string experimentsFileName(const std::string& task_set);

/// Reads a whole experiments file (gzip or plain); throws FileFormatError.
std::vector<TaskExperiment> readExperimentsFile(const std::string& path);

}  // namespace qplan::bench
