#pragma once
// `qplan check-plugin`: the conformance checks of a plugin's kind
// (runtime/check/), each in a child process of its own, so that a crash or a
// hang is one failed check and the run goes on; the checks that count heap
// allocations run in the allocation checker executable (docs/plugins.md,
// "Checking a plugin").
#include <string>
#include <vector>

namespace qplan::app {

struct CheckPluginOptions {
  std::string plugin;                  // a name on the search path, or a file
  std::vector<std::string> overrides;  // --set key=value
  std::string config;                  // --config: check with this run config's section
  /// A check still running after this long is stopped and fails (0: never).
  double check_timeout_seconds = 600;
  std::string command_line;  // for the debugging hint of a crash
};

/// Runs the checks, one line each on stdout. Returns 0 (all passed or
/// skipped) or kExitChecksFailed; throws PluginError when the plugin cannot
/// be loaded and ConfigError for bad params or config, before any check runs.
int runCheckPlugin(const CheckPluginOptions& options);

/// The allocation checker beside this executable, else in the install
/// layout's bin/ (<core library folder>/../bin); QPLAN_ALLOCATION_CHECKER
/// overrides both. Empty when there is none; `searched` lists where it looked.
std::string findAllocationChecker(std::vector<std::string>& searched);

}  // namespace qplan::app
