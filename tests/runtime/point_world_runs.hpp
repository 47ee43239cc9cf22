// Shared by the runtime's training tests (test_resume_rules,
// test_training_point_world): training runs of plugins/point_world's config
// through qplan::runtime::train, and what two runs of one config must share.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/params.hpp"
#include "test_util.hpp"

namespace qplan_test {

/// plugins/point_world/point_world.yaml (point_world, sector3, double_bp_q,
/// replay_uniform) with `overrides` applied (`--set` syntax).
inline qplan::Params pointWorldConfig(const std::vector<std::string>& overrides = {}) {
  qplan::Params config = qplan::loadConfigFile(std::string(QPLAN_SOURCE_DIR) +
                                               "/plugins/point_world/point_world.yaml");
  for (const auto& o : overrides) config.applyOverride(o);
  return config;
}

/// What two runs of the same config write alike, in any folders:
/// weights.qpw byte for byte, metrics.csv without its wall_seconds column,
/// summary.json without its wall times (docs/reliability.md, "Resume") and
/// the path of its weights.
struct RunOutputs {
  std::string weights;
  std::string metrics;
  std::string summary;
  bool operator==(const RunOutputs& o) const {
    return weights == o.weights && metrics == o.metrics && summary == o.summary;
  }
};

inline RunOutputs runOutputs(const std::filesystem::path& dir) {
  RunOutputs out;
  out.weights = readFile((dir / "weights.qpw").string());
  std::istringstream rows(readFile((dir / "metrics.csv").string()));
  std::string row;
  while (std::getline(rows, row)) {
    const auto last = row.rfind(',');
    if (out.metrics.empty()) {
      EXPECT_EQ(row.substr(last + 1), "wall_seconds");
    }
    out.metrics += row.substr(0, last) + "\n";
  }
  nlohmann::json summary = nlohmann::json::parse(readFile((dir / "summary.json").string()));
  summary.erase("train_wall_seconds");
  summary.erase("weights");
  summary["test"].erase("wall_seconds");
  out.summary = summary.dump();
  return out;
}

inline std::ostream& operator<<(std::ostream& os, const RunOutputs& o) {
  return os << "metrics.csv:\n" << o.metrics << "summary.json: " << o.summary;
}

}  // namespace qplan_test
