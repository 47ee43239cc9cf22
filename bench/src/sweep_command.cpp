#include "qplan/bench/sweep_command.hpp"

#include "qplan/bench/bench_config.hpp"
#include "qplan/bench/bench_merge.hpp"
#include "qplan/runtime/sweep_commands.hpp"

namespace qplan::bench {

void registerBenchSweepCommand(const BenchOptions& options) {
  runtime::SweepCommand command;
  command.config_hash = [](const runtime::SweepJob& job) {
    std::vector<std::string> overrides = job.overrides;
    if (job.seed >= 0) overrides.push_back("seed=" + std::to_string(job.seed));
    BenchSelection selection;
    if (!job.task_set.empty()) selection.task_sets = {job.task_set};
    if (!job.planner.empty()) selection.planners = {job.planner};
    selection.shard = job.shard;
    selection.shards = job.shards;
    return readBenchConfig(job.config, overrides, selection).config_hash;
  };
  command.merge_shards = [options](const std::vector<std::string>& shard_dirs,
                                   const std::string& out_dir) {
    return mergeBenchShards(shard_dirs, out_dir, options);
  };
  runtime::registerSweepCommand("bench", std::move(command));
}

}  // namespace qplan::bench
