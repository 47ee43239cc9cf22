#pragma once
// `qplan merge DIR` (issue #13, docs/scale-out.md): joins the finished jobs of
// the sweep in DIR (DIR/sweep.json, DIR/jobs/<id>/) into DIR/merged/:
//   - table.csv, table.md, table.json: per config, variant, algorithm (bench:
//     planner) and stage (bench: task set), the test success rate's mean,
//     standard deviation and 95% t interval over seeds, the per-seed values
//     and the mean path ratio (timings are left out: the table of a sweep is
//     the same however it was scheduled);
//   - episodes/<row>.jsonl.gz (curriculum): every seed's test episodes of a
//     row, concatenated in seed order, for scripts/verify_episodes.py;
//   - bench/<group>/ (bench with shards): the shards of each grid point
//     merged into one bench folder by the step the bench registers
//     (sweep_commands.hpp; qplan/bench/bench_merge.hpp), for
//     scripts/verify_bench_paths.py and Planner Arena;
//   - report.md and figures/: scripts/report/sweep_report.py (curves with
//     seed bands).
// DIR/merged is built as DIR/merged.partial and renamed into place whole.
// A job that is missing or not complete, or a complete curriculum job
// without a stage's test_episodes.jsonl.gz, is named on stderr; then the
// exit status is 1 and nothing is merged, unless --allow-partial (the table
// then holds what finished, and says so: "missing", "failed",
// "missing_files"). A report script that is missing or fails is exit 1,
// naming it.
#include <string>

namespace qplan::runtime {

struct MergeOptions {
  bool allow_partial = false;
  std::string report_script;  ///< sweep_report.py ("" : no report)
  std::string python = "/usr/bin/python3";
};

int runMerge(const std::string& dir, const MergeOptions& options);

}  // namespace qplan::runtime
