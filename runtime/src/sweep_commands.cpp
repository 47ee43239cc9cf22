#include "qplan/runtime/sweep_commands.hpp"

#include <map>

#include "qplan/errors.hpp"

namespace qplan::runtime {

namespace {

std::map<std::string, SweepCommand>& commands() {
  static std::map<std::string, SweepCommand> registered;
  return registered;
}

}  // namespace

void registerSweepCommand(const std::string& name, SweepCommand command) {
  commands()[name] = std::move(command);
}

const SweepCommand& sweepCommand(const std::string& name) {
  const auto it = commands().find(name);
  if (it == commands().end())
    throw ConfigError("`" + name + "` jobs: this qplan was built without qplan " + name +
                      " (-DQPLAN_WITH_OMPL=OFF); rebuild with -DQPLAN_WITH_OMPL=ON to run or "
                      "merge them");
  return it->second;
}

}  // namespace qplan::runtime
