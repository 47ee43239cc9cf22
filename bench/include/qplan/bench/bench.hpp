#pragma once
// `qplan bench CONFIG` (issue #4 §6): learned planners, hybrid mode, OMPL's
// planners and grid A* on the same tasks, in the same run, under
// ompl::tools::Benchmark. Writes, into the output folder:
//   - results.csv: one row per (task, planner) run;
//   - summary.json and summary.md: per task set and planner, success rate,
//     path-length ratio to the grid optimum, median / p95 time per query,
//     median collision checks per query; summary.json's `plugins` also
//     records, per learned planner, the sensor and policy plugin files it
//     loaded (role, name, kind, version, ABI, interface hash, resolved path;
//     the format of `qplan train`'s summary.json);
//   - <task set>.log: OMPL's benchmark log (one experiment per task set, one
//     run per task and planner), for ompl_benchmark_statistics / Planner Arena;
//   - paths.jsonl.gz: every run's map, start, goal, robot radius, path and
//     claimed outcome (scripts/verify_bench_paths.py replays the claims);
//   - run.json: the run's manifest (kind bench, command, config_hash, state
//     running / complete / failed; qplan/runtime/run_folder.hpp);
//   - with --shard i/N only: <task set>.experiments.jsonl.gz, what `qplan
//     merge` needs to rebuild one OMPL log per task set from the shards
//     (bench_experiments.hpp).
// --task-set, --planner and --shard run a part of the file (BenchSelection
// in bench_config.hpp); `qplan merge` joins the shards of a sweep.
// The parts: bench_config (the YAML, validated), bench_runner (tasks x
// planners), bench_report (the files). See docs/ompl-bridge.md for the config
// format.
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
