#pragma once
// `qplan merge` (issue #13), the bench part: joins the output folders of
// `qplan bench --shard i/N` for i = 0..N-1 (one bench file, one selection)
// into one folder holding what a single-process run writes -- results.csv
// and paths.jsonl.gz (rows in task order), one OMPL log per task set rebuilt
// from the shards' per-task experiments (bench_experiments.hpp), bench.db
// with one run row per run, summary.md and summary.json recomputed from the
// merged rows by the same BenchSummary -- the same content as a
// single-process run's, timings, host and start times aside.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "qplan/bench/bench.hpp"

namespace qplan::bench {

/// `shard_dirs[i]` is shard i/N's complete output folder (N = size). Writes
/// into `out_dir` (created; its files written atomically). Returns the
/// merged summary.json. Throws FileFormatError naming the file and line when
/// a shard is malformed, incomplete or from another bench or split.
nlohmann::json mergeBenchShards(const std::vector<std::string>& shard_dirs,
                                const std::string& out_dir, const BenchOptions& options);

}  // namespace qplan::bench
