#pragma once
// The command line of `qplan plan` (CLI11): its options, the parser-level
// checks (usage errors, exit 64) and the call to runPlan (plan_command.hpp).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "plan_command.hpp"

namespace qplan::app {

class PlanCommand {
 public:
  /// Adds the `plan` subcommand to `cli`; `path_check` validates path
  /// arguments (qplan's non-empty check). Keep the object alive while `cli`
  /// parses.
  PlanCommand(CLI::App& cli, const CLI::Validator& path_check);
  /// Whether the parsed command line chose `plan`.
  bool selected() const { return static_cast<bool>(*sub_); }
  /// After parsing: the checks across options ("" or the usage problem:
  /// an unknown --planner without --bench-config, a learned planner without
  /// --config/--weights, --config/--weights beside --bench-config), then
  /// fills the options from the parsed strings.
  std::string finishParsing();
  /// runPlan with the options, recording `command_line` in path.json.
  int run(const std::string& command_line);

 private:
  CLI::App* sub_ = nullptr;
  PlanOptions options_;
  std::string start_, goal_;
  std::vector<std::string> planners_;
  CLI::Option* radius_ = nullptr;
  CLI::Option* time_limit_ = nullptr;
};

}  // namespace qplan::app
