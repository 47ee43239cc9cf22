#pragma once
// `qplan merge DIR`: joins the finished jobs of the sweep in DIR
// (DIR/sweep.json, DIR/jobs/<id>/) into DIR/merged/: the table of success
// rates over seeds, a curriculum's episodes, a sharded bench's folders
// (merged by the step the bench registers, sweep_commands.hpp) and the report.
// What each file holds: docs/scale-out.md, "The job model".
//
// DIR/merged is built as DIR/merged.partial and renamed into place whole.
// Exit status 1, nothing merged, when a job is missing or incomplete (named on
// stderr), unless allow_partial; also 1 when the report script is missing or
// fails, naming it.
#include <string>

namespace qplan::runtime {

struct MergeOptions {
  bool allow_partial = false;
  std::string report_script;  ///< sweep_report.py ("" : no report)
  std::string python = "/usr/bin/python3";
};

int runMerge(const std::string& dir, const MergeOptions& options);

}  // namespace qplan::runtime
