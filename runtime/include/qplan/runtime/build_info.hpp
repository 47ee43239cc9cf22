#pragma once
// What this qplan was built from and with, for the records of its runs:
// run.json (train, curriculum, bench) and bench summaries hold it as "build"
// (docs/reliability.md, "What a run records"). The definition is generated at
// build time (cmake/QplanBuildInfo.cmake), so a new commit recompiles one
// small file. Thread safe.
#include <string>

namespace qplan::runtime {

struct BuildInfo {
  /// `git rev-parse HEAD` of the source tree at build time, or "not a git
  /// checkout".
  const char* git_commit;
  /// Whether the tree's tracked files differed from that commit.
  bool git_modified;
  /// The C++ compiler: CMake's id and version, e.g. "GNU 12.2.0".
  const char* compiler;
  /// The instruction set libqplan_runtime is compiled for
  /// (qplan/instruction_set.hpp), e.g. "sse2" for the portable build.
  const char* instruction_set;
};
const BuildInfo& buildInfo();

/// buildInfo() as a JSON object text: {"git_commit", "git_modified",
/// "compiler", "instruction_set"}. Records add what they know beside it, e.g.
/// the policy's "kernel_instruction_set" (PolicySpecs).
std::string buildInfoJson();

}  // namespace qplan::runtime
