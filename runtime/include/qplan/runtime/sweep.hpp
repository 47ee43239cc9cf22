#pragma once
// `qplan sweep SWEEP.yaml` (issue #13, docs/scale-out.md): runs the jobs of a
// sweep file (sweep_file.hpp), each as its own `qplan train|curriculum|bench`
// process into OUT/jobs/<id>/, the ordinary output folder of that command
// with its run.json manifest. It schedules nothing itself: an engine (GNU
// parallel, a Slurm array) starts one `qplan sweep` per job or shard.
//
// Per selected job, in --list order:
//   - OUT/jobs/<id>.lock is taken (flock); a job locked by another process
//     is reported busy and counts as not done;
//   - run.json complete, with the config hash this job has now, and every
//     file a complete run of its kind has: skipped (a missing one is named
//     and the job is run again, with --overwrite);
//     complete with another hash: failed (the config changed under the same
//     job; remove the folder to redo it);
//   - run.json running or failed (an interrupted or failed run): train and
//     curriculum resume it (--resume), bench runs it again;
//   - no run.json: run fresh.
// OUT/sweep.json records the jobs (written by every invocation, the same
// content; a different sweep in the same OUT is refused), and
// OUT/logs/<id>.json each run's wall time, peak RSS and exit code.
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
