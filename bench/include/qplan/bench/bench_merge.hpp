#pragma once
// `qplan merge`, the bench part: joins the output folders of
// `qplan bench --shard i/N` for i = 0..N-1 (one bench file, one selection)
// into one folder with the content a single-process run writes, timings, host
// and start times aside (what it holds: docs/scale-out.md, "The job model").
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
