#pragma once
// `qplan bench CONFIG`: learned planners, hybrid mode, OMPL's planners and
// grid A* on the same tasks, in the same run, under ompl::tools::Benchmark,
// into one output folder. The config, every key and every file written:
// docs/ompl-bridge.md, "qplan bench"; shards and their merge:
// docs/scale-out.md. The parts: bench_config (the YAML, validated),
// bench_runner (tasks x planners), bench_report (the files).
#include <string>
#include <vector>

namespace qplan::bench {

struct BenchOptions {
  std::vector<std::string> overrides;  ///< --set key.path=value
  std::vector<std::string> task_sets;  ///< --task-set (empty: all)
  std::vector<std::string> planners;   ///< --planner (empty: all)
  std::string shard;                   ///< --shard i/N (empty: the whole bench)
  std::string command_line;            ///< recorded in run.json
  bool quiet = false;
  /// OMPL's ompl_benchmark_statistics.py; when it exists, the logs are
  /// converted into <out>/bench.db and its runs table is checked.
  std::string statistics_script;
  std::string python = "/usr/bin/python3";
};

/// Runs the benchmark; returns the process exit code. Throws ConfigError /
/// FileFormatError / PluginError on bad input (before anything is written).
int runBench(const std::string& config_path, const std::string& out_dir,
             const BenchOptions& options);

}  // namespace qplan::bench
