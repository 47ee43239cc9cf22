#pragma once
// The commands `qplan sweep` runs and `qplan merge` joins beyond runtime's
// own train and curriculum. `qplan bench` is one: the bench library
// registers it (qplan/bench/sweep_command.hpp), so that sweep and merge
// need neither the bench library nor OMPL. A build without OMPL
// (-DQPLAN_WITH_OMPL=OFF) registers none; `qplan sweep` then refuses a sweep
// of bench jobs before writing anything (exit 2). docs/scale-out.md
//
// Names nlohmann::json (a private dependency of libqplan_runtime), like
// sweep_file.hpp: shared by the runtime and the bench library, not installed.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "qplan/runtime/sweep_file.hpp"

namespace qplan::runtime {

struct SweepCommand {
  /// The config_hash that a run of `job` records in its run.json, computed
  /// as the command itself computes it (so an edited input is noticed).
  std::function<std::string(const SweepJob& job)> config_hash;
  /// Joins the complete output folders of one grid point's shards
  /// (`shard_dirs[i]`: shard i of N) into `out_dir`; returns the merged
  /// summary.json.
  std::function<nlohmann::json(const std::vector<std::string>& shard_dirs,
                               const std::string& out_dir)>
      merge_shards;
};

/// Registers (or replaces) the command `name` ("bench").
void registerSweepCommand(const std::string& name, SweepCommand command);
/// The registered command `name`; throws ConfigError, saying that this qplan
/// was built without it, when none is registered.
const SweepCommand& sweepCommand(const std::string& name);

}  // namespace qplan::runtime
