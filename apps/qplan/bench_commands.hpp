#pragma once
// `qplan bench` and `qplan plan` on qplan's command line. Built with OMPL
// (QPLAN_HAVE_BENCH): the commands themselves, over libqplan_bench and
// plan_cli. Built with -DQPLAN_WITH_OMPL=OFF: two placeholders in their
// place, each a usage error (exit 64) that names the option to rebuild with.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "plugins_command.hpp"

namespace qplan::app {

class BenchCommands {
 public:
  /// Adds `bench`, then `plan`, to `cli`; `path_check` validates path
  /// arguments. Keep the object alive while `cli` parses.
  BenchCommands(CLI::App& cli, const CLI::Validator& path_check);
  ~BenchCommands();
  /// Whether the parsed command line chose `bench` or `plan`.
  bool selected() const;
  /// After parsing: "" or the usage problem, prefixed with the command
  /// ("plan: ..."; either command when qplan was built without OMPL).
  std::string finishParsing();
  /// Runs the chosen command, recording `command_line`; returns the exit code.
  int run(const std::string& command_line);
  /// Registers `bench` with `qplan sweep` and `qplan merge` (with `python`
  /// for its bench.db); nothing without OMPL.
  void registerSweepCommand(const std::string& python);

  /// The bench planner types (bridge::PlannerRegistry's); none without OMPL.
  static std::vector<std::string> plannerTypes();
  /// What a planner entry {type: `type`} plus `overrides` reads (`qplan
  /// plugins --params TYPE`), with the bench's default time_limit and
  /// simplify_time. `type` is not listed; a default that is the entry's name
  /// (an `ompl` entry's `planner`) shows as "(the entry's name)", and an
  /// `ompl` entry is read with `planner` set to the first OMPL planner name,
  /// as its name is no planner's. Throws std::logic_error without OMPL.
  static ParamsListing plannerParams(const std::string& type,
                                     const std::vector<std::string>& overrides);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qplan::app
