#pragma once
// Runs an external tool (the report script, OMPL's ompl_benchmark_statistics)
// without a shell, so that paths need no quoting.
#include <string>
#include <vector>

namespace qplan::runtime {

/// Runs args[0] (looked up on PATH) with `args` and waits for it. With
/// `output_path`, its stdout and stderr are collected and written to that
/// file atomically (qplan/file_io.hpp) after it exits; else they are
/// inherited. Returns its exit code; 127 when it could not be started, 128
/// + the signal when a signal ended it. Throws Error when fork or wait fail or
/// the output cannot be written.
/// What the child used (wait4's rusage of that child and the children it
/// waited for).
struct ProcessUsage {
  long max_rss_kb = 0;
  double user_seconds = 0.0, system_seconds = 0.0;
};

int runProcess(const std::vector<std::string>& args, const std::string& output_path = "",
               ProcessUsage* usage = nullptr);

/// Runs the report script `script` with `python` and `args` as a step of its
/// own (docs/reliability.md): 0 when it succeeded; otherwise a line on stderr
/// "<who>: the report script <script> <how it failed> ...; <consequence>" and
/// 1, an "other" error, whether the script is missing, could not be started,
/// exited non-zero or was killed (never the script's or python's own code).
int runReportStep(const std::string& who, const std::string& python, const std::string& script,
                  const std::vector<std::string>& args, const std::string& consequence);

/// Debian's python3 (QPLAN_PYTHON overrides): its packages (python3-matplotlib)
/// are the ones install-deps.sh installed, which a pyenv shim on PATH may lack.
std::string systemPython();

}  // namespace qplan::runtime
