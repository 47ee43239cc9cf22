#include "check_plugin_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "qplan/check/child_process.hpp"
#include "qplan/check/plugin_checks.hpp"
#include "qplan/data_files.hpp"
#include "qplan/errors.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/runtime/exit_codes.hpp"

namespace qplan::app {

namespace fs = std::filesystem;

namespace {

/// The descriptor the allocation checker writes its report to.
constexpr int kReportFd = 3;

std::string formatSeconds(double seconds) {
  std::ostringstream s;
  s << seconds;
  return s.str();
}

/// What to do about a crash: the usual cause out of tree, and the debugger.
std::string crashHint(const CheckPluginOptions& options) {
  return "if the plugin was built against other qplan headers than this qplan's, rebuild it "
         "against the installed ones (`qplan plugins` shows whether it loads, and its "
         "interface hash); otherwise debug it: gdb -ex 'set follow-fork-mode child' -ex run "
         "--args " +
         options.command_line;
}

/// The result of a check from how its child process ended.
check::CheckResult resultOf(const check::ChildOutcome& outcome, const std::string& who,
                            const CheckPluginOptions& options) {
  using End = check::ChildOutcome::End;
  check::CheckResult result;
  switch (outcome.end) {
    case End::Reported:
      if (check::decodeResult(outcome.report, result)) return result;
      return {check::Status::Fail, who + " ended without reporting a result"};
    case End::Crashed:
      return {check::Status::Fail,
              "crashed (" + check::signalName(outcome.signal) + "); " + crashHint(options)};
    case End::Exited:
      return {check::Status::Fail,
              who + " exited with code " + std::to_string(outcome.exit_code) +
                  " before reporting a result (did the plugin call exit()? anything it printed "
                  "is above)"};
    case End::TimedOut:
      return {check::Status::Fail,
              "no result after " + formatSeconds(options.check_timeout_seconds) +
                  " s: the check was stopped (a hang in the plugin?); --check-timeout SECONDS "
                  "allows longer"};
  }
  return {check::Status::Fail, "?"};
}

/// Creates and configures the plugin once in a child process, as the checks
/// will: a load or configure error is thrown here with its usual exit code
/// (not a check failure), and a crash is a PluginError, not the end of qplan.
void preflightInChild(const check::ResolvedPlugin& plugin, const CheckPluginOptions& options) {
  const auto outcome = check::runInChild(
      [&]() -> std::string {
        try {
          check::preflight(plugin.info.kind, plugin.target);
          return "0\n";
        } catch (const std::exception& e) {
          return std::to_string(runtime::exitCodeOf(e)) + "\n" + e.what();
        }
      },
      options.check_timeout_seconds);
  const std::string what = "plugin '" + plugin.info.name + "' (" + plugin.info.path + ")";
  using End = check::ChildOutcome::End;
  if (outcome.end == End::Crashed)
    throw PluginError(what + " crashed (" + check::signalName(outcome.signal) +
                      ") while being created and configured; " + crashHint(options));
  if (outcome.end == End::TimedOut)
    throw PluginError(what + " was not created and configured after " +
                      formatSeconds(options.check_timeout_seconds) +
                      " s (a hang in the plugin?); --check-timeout SECONDS allows longer");
  const std::size_t newline = outcome.report.find('\n');
  if (outcome.end != End::Reported || newline == std::string::npos)
    throw PluginError(what + " ended the process while being created and configured (exit code " +
                      std::to_string(outcome.exit_code) + ")");
  const int code = std::atoi(outcome.report.substr(0, newline).c_str());
  const std::string message = outcome.report.substr(newline + 1);
  if (code == 0) return;
  if (code == 2) throw ConfigError(message);
  if (code == 3) throw PluginError(message);
  if (code == 4) throw FileFormatError(message);
  throw Error(message);
}

/// The allocation checker's command line for check `name`.
std::vector<std::string> checkerCommand(const std::string& checker, const std::string& name,
                                        const check::ResolvedPlugin& plugin,
                                        const CheckPluginOptions& options) {
  std::vector<std::string> argv{checker, plugin.target.plugin, name};
  if (!options.config.empty()) argv.insert(argv.end(), {"--config", options.config});
  for (const auto& o : options.overrides) argv.insert(argv.end(), {"--set", o});
  argv.insert(argv.end(), {"--report-fd", std::to_string(kReportFd)});
  return argv;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

std::string findAllocationChecker(std::vector<std::string>& searched) {
  if (const char* given = std::getenv("QPLAN_ALLOCATION_CHECKER")) {
    searched = {std::string(given) + " (QPLAN_ALLOCATION_CHECKER)"};
    return ::access(given, X_OK) == 0 ? given : "";
  }
  std::vector<fs::path> folders;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) folders.push_back(self.parent_path());
  folders.push_back(fs::path(coreLibraryDirectory()).parent_path() / "bin");
  searched.clear();
  for (const auto& folder : folders) {
    const fs::path candidate = (folder / check::kAllocationChecker).lexically_normal();
    searched.push_back(candidate.string());
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

int runCheckPlugin(const CheckPluginOptions& options) {
  PluginLoader loader;
  const check::ResolvedPlugin plugin =
      check::resolvePlugin(options.plugin, options.overrides, options.config, loader);
  const PluginInfo& info = plugin.info;
  preflightInChild(plugin, options);
  std::printf("checking %s '%s' %s (%s)\n", info.kind.c_str(), info.name.c_str(),
              info.version.c_str(), info.path.c_str());
  if (!options.config.empty())
    std::printf("params: %s of %s\n", check::configSectionPath(info.kind).c_str(),
                options.config.c_str());
  for (const auto& injected : check::injectedParams(info.kind, plugin.target))
    std::printf("set by the checker: %s (%s; --set to choose otherwise)\n",
                injected.assignment.c_str(), injected.why.c_str());
  const auto& checks = check::checksFor(info.kind);
  std::vector<std::string> searched;
  std::string checker;
  bool counts_allocations = false;
  for (const auto& c : checks) counts_allocations = counts_allocations || c.counts_allocations;
  if (counts_allocations) {
    checker = findAllocationChecker(searched);
    std::printf("allocation checks: %s\n",
                checker.empty()
                    ? ("none, no allocation checker (looked for " + joined(searched) + ")").c_str()
                    : checker.c_str());
  }
  int passed = 0, failed = 0, skipped = 0;
  const auto report = [&](const std::string& name, const check::CheckResult& r) {
    std::printf("%s %s%s%s\n", check::toString(r.status), name.c_str(),
                r.message.empty() ? "" : ": ", r.message.c_str());
    std::fflush(stdout);
    if (r.status == check::Status::Pass) ++passed;
    if (r.status == check::Status::Fail) ++failed;
    if (r.status == check::Status::Skip) ++skipped;
  };
  if (check::isPluginPath(options.plugin)) {
    // The loader finds a plugin by its file name: qplan_<declared name>.so.
    const std::string expected = "qplan_" + info.name + ".so";
    const std::string actual = fs::path(plugin.target.plugin).filename().string();
    report(
        "FileNameMatchesTheDeclaredName",
        actual == expected
            ? check::CheckResult{}
            : check::CheckResult{check::Status::Fail,
                                 "the file is " + actual + " but the plugin declares itself '" +
                                     info.name + "'; qplan finds it by name only as " + expected});
  }
  for (const auto& c : checks) {
    if (c.counts_allocations && checker.empty()) {
      report(c.name, {check::Status::Skip, "allocation counting unavailable: no " +
                                               std::string(check::kAllocationChecker) +
                                               " (looked for " + joined(searched) + ")"});
    } else if (c.counts_allocations) {
      report(c.name, resultOf(check::runProgram(checkerCommand(checker, c.name, plugin, options),
                                                kReportFd, options.check_timeout_seconds),
                              check::kAllocationChecker, options));
    } else {
      report(c.name,
             resultOf(check::runInChild([&] { return check::encodeResult(c.run(plugin.target)); },
                                        options.check_timeout_seconds),
                      "the check's process", options));
    }
  }
  std::printf("%d passed, %d failed, %d skipped: %s %s\n", passed, failed, skipped,
              info.name.c_str(), failed ? "FAILED its checks" : "passed its checks");
  return failed ? runtime::kExitChecksFailed : 0;
}

}  // namespace qplan::app
