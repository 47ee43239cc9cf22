// qplan_check_allocations: runs one check of `qplan check-plugin` that counts
// heap allocations. It links qplan_alloc_counter, which interposes malloc and
// replaces operator new for the whole process; the qplan binary does not, and
// runs these checks through this program (docs/plugins.md, "Checking a plugin").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "qplan/check/child_process.hpp"
#include "qplan/check/linked_allocation_counter.hpp"
#include "qplan/check/plugin_checks.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/runtime/exit_codes.hpp"

namespace {

using namespace qplan;

/// This executable counts (unless a sanitizer owns malloc).
const bool kCounterInstalled = check::installLinkedAllocationCounter();

int run(const std::string& plugin, const std::string& check_name, const std::string& config,
        const std::vector<std::string>& overrides, int report_fd) {
  PluginLoader loader;
  const check::ResolvedPlugin resolved = check::resolvePlugin(plugin, overrides, config, loader);
  const check::Check& chk = check::checkNamed(resolved.info.kind, check_name);
  const check::CheckResult result = chk.run(resolved.target);
  if (report_fd >= 0) return check::writeAll(report_fd, check::encodeResult(result)) ? 0 : 1;
  std::printf("%s %s%s%s\n", check::toString(result.status), chk.name.c_str(),
              result.message.empty() ? "" : ": ", result.message.c_str());
  return result.status == check::Status::Fail ? runtime::kExitChecksFailed : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Runs one allocation-counting check of `qplan check-plugin` on a plugin"};
  std::string plugin, check_name, config;
  std::vector<std::string> overrides;
  int report_fd = -1;
  cli.add_option("plugin", plugin, "Plugin name on the search path, or a path to a .so file")
      ->required();
  cli.add_option("check", check_name, "The check's name, e.g. LearnAndActDoNotAllocateOnceWarmedUp")
      ->required();
  cli.add_option("--config", config, "Check with this run config's section for the plugin");
  cli.add_option("--set", overrides, "A parameter of the plugin: key=value (repeatable)");
  cli.add_option("--report-fd", report_fd,
                 "Write the encoded result to this file descriptor instead of printing it");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : runtime::kExitUsage;
  }
  (void)kCounterInstalled;
  try {
    return run(plugin, check_name, config, overrides, report_fd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s: %s\n", check::kAllocationChecker, runtime::errorLabelOf(e),
                 e.what());
    return runtime::exitCodeOf(e);
  }
}
