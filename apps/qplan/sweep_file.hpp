#pragma once
// `qplan sweep` (issue #13), part 1: a sweep file expanded into its jobs.
//
//   name: paper-qplan-3seeds      # default: the file's stem
//   command: curriculum           # train | curriculum | bench
//   configs:                      # label: config path (relative to this file);
//                                 # or a list of paths, labelled <folder>-<stem>
//     paper: ../paper/curriculum.yaml
//     qplan: ../qplan/curriculum.yaml
//   seeds: [1, 2, 3]              # curriculum --seed / train and bench --set seed=
//   algorithms: [double_bp_q, double_q_tabular]   # curriculum --algorithm, one job each
//   variants:                     # named --set groups, one job each (default: none)
//     base: []
//     lr3: [policy.lr=0.003]
//   set: [training.checkpoint_seconds=60]          # --set on every job
//   task_sets: [room-32-32-4]     # bench --task-set, one job each
//   planners: [GridAStar]         # bench --planner, one job each
//   shards: 4                     # bench --shard i/4: each grid point in 4 jobs
//   out: runs/sweeps/paper-qplan  # default runs/sweeps/<name>, relative to the
//                                 # current folder; `qplan sweep --out` wins
//
// The grid is configs x variants x algorithms x task_sets x planners x seeds
// x shards, in that order (the --list order; --shard i/N takes every N-th).
// A job's id depends only on the job: its command, config label and path as
// written, overrides, seed, algorithm, task set, planner and shard (a
// readable prefix, then 8 hex digits of FNV-1a over all of them), so adding a
// seed or a config adds jobs without renaming the others. A sweep folder
// may grow that way (sweep.json is rewritten with the new jobs); a sweep
// that drops jobs of the record is refused.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qplan::app {

struct SweepJob {
  std::string id;
  std::string command;                 ///< train | curriculum | bench
  std::string config;                  ///< the config's path, resolved
  std::string config_label;            ///< its label in `configs`
  std::string variant;                 ///< "" without `variants`
  std::string algorithm;               ///< curriculum: "" = every algorithm of the file
  long seed = -1;                      ///< -1: the config's own
  std::string task_set, planner;       ///< bench: "" = all
  int shard = 0, shards = 1;           ///< bench
  std::vector<std::string> overrides;  ///< `set`, then the variant's

  /// The job's grid point without command and shard: label[-variant][-sSEED]
  /// [-algorithm][-task set][-planner] (the readable part of the id; the
  /// shards of one bench point share it).
  std::string gridPoint() const;
  /// The qplan arguments (after the program name) that run it into `out_dir`.
  std::vector<std::string> arguments(const std::string& out_dir, bool resume) const;
  nlohmann::json toJson() const;
};

struct Sweep {
  std::string path;  ///< the sweep file
  std::string name;
  std::string command;
  std::string out;  ///< the `out` key or its default
  std::vector<SweepJob> jobs;
};

/// Reads and expands a sweep file; throws ConfigError naming the file, line
/// and key on bad input (unknown keys, an empty axis, an axis the command has
/// not, duplicate values, a missing config file).
Sweep readSweepFile(const std::string& path);

/// DIR/sweep.json: the sweep's name, file, command and every job (the input
/// of `qplan merge`).
nlohmann::json sweepRecord(const Sweep& sweep);
/// Reads it back (for `qplan merge`); throws FileFormatError naming the key.
Sweep sweepFromRecord(const nlohmann::json& record, const std::string& where);

}  // namespace qplan::app
