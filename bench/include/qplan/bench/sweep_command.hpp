#pragma once
// `qplan bench` as a command of `qplan sweep` and `qplan merge`, which live
// in the runtime and know only train and curriculum themselves
// (qplan/runtime/sweep_commands.hpp).
#include "qplan/bench/bench.hpp"

namespace qplan::bench {

/// Registers `bench` with the runtime's sweep and merge: a job's config hash
/// is readBenchConfig's (the whole config is read, so that an edited map,
/// scenario, environment config or weights file changes it), and the shards
/// of a grid point are joined by mergeBenchShards with `options`
/// (statistics_script and python, for bench.db).
void registerBenchSweepCommand(const BenchOptions& options);

}  // namespace qplan::bench
