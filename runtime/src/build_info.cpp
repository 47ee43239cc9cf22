#include "qplan/runtime/build_info.hpp"

#include <nlohmann/json.hpp>

namespace qplan::runtime {

std::string buildInfoJson() {
  const BuildInfo& b = buildInfo();
  return nlohmann::json{{"git_commit", b.git_commit},
                        {"git_modified", b.git_modified},
                        {"compiler", b.compiler},
                        {"instruction_set", b.instruction_set}}
      .dump();
}

}  // namespace qplan::runtime
