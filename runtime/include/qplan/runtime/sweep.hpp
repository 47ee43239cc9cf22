#pragma once
// `qplan sweep SWEEP.yaml`: runs the jobs of a sweep file (sweep_file.hpp),
// each as its own `qplan train|curriculum|bench` process into OUT/jobs/<id>/,
// the ordinary output folder of that command with its run.json manifest. It
// schedules nothing itself: an engine (GNU parallel, a Slurm array) starts one
// `qplan sweep` per job or shard. Which jobs are skipped, resumed or run
// again, and what OUT holds: docs/scale-out.md, "The job model".
//
// Exit status: 0 when every selected job is complete, 1 otherwise.
#include <string>
#include <vector>

namespace qplan::runtime {

struct SweepOptions {
  std::string out;                ///< --out ("": the sweep file's `out`)
  bool list = false;              ///< --list: print the ids, run nothing
  bool long_list = false;         ///< --long: with --list, also each command (shell-quoted)
  std::vector<std::string> jobs;  ///< --job ID (repeatable)
  std::string shard;              ///< --shard i/N
};

int runSweep(const std::string& sweep_path, const SweepOptions& options);

/// Parses `--shard i/N` ("2/4": 0 <= i < N <= 100000) into `shard` and
/// `shards` (`qplan sweep --shard`, `qplan bench --shard`); throws
/// ConfigError naming `option` and what was expected.
void parseShard(const std::string& text, const std::string& option, int& shard, int& shards);

}  // namespace qplan::runtime
