// Key functions: defining each interface's destructor here puts its vtable and
// type_info in libqplan_core only, so dynamic_cast works across dlopen'ed
// plugins loaded with RTLD_LOCAL.
#include <algorithm>

#include "qplan/environment.hpp"
#include "qplan/errors.hpp"
#include "qplan/learner.hpp"
#include "qplan/plugin.hpp"
#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"
#include "qplan/sensor.hpp"
#include "qplan/world.hpp"

namespace qplan {
PluginBase::~PluginBase() = default;
WorldQuery::~WorldQuery() = default;
Sensor::~Sensor() = default;
Environment::~Environment() = default;
EpisodeMetrics Environment::episodeMetrics(bool /*with_optimum*/) const {
  return {};
}
const ClippedReadings* Environment::clippedReadings() const {
  return nullptr;
}
Policy::~Policy() = default;
Learner::~Learner() = default;
void Learner::saveCheckpoint(const std::string& /*path*/) const {
  throw PluginError(
      "this policy plugin does not support checkpoints (its learnerSpecs() are not resumable)");
}
void Learner::loadCheckpoint(const std::string& /*path*/) {
  throw PluginError(
      "this policy plugin does not support checkpoints (its learnerSpecs() are not resumable)");
}
std::string progressNamesProblem(const std::vector<std::string>& names) {
  static const char* const fixed[] = {"round",       "learn_calls",       "env_steps",
                                      "episodes",    "eval_success_rate", "mean_loss",
                                      "wall_seconds"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    const bool chars = !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    const std::string shown = "'" + n.substr(0, 64) + (n.size() > 64 ? "...'" : "'");
    if (!chars) return "progress value name " + shown + ": expected 1 to 64 of [a-z0-9_]";
    for (const char* f : fixed)
      if (n == f) return "progress value name " + shown + " is one of metrics.csv's own columns";
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == n) return "progress value name " + shown + " is given twice";
  }
  return {};
}

Learner* learnerOf(Policy& policy) {
  return dynamic_cast<Learner*>(&policy);
}
const Learner* learnerOf(const Policy& policy) {
  return dynamic_cast<const Learner*>(&policy);
}
ReplayBuffer::~ReplayBuffer() = default;
void ReplayBuffer::saveCheckpoint(const std::string& /*path*/) const {
  throw PluginError(
      "this replay_buffer plugin does not support checkpoints (its specs() are not resumable)");
}
void ReplayBuffer::loadCheckpoint(const std::string& /*path*/) {
  throw PluginError(
      "this replay_buffer plugin does not support checkpoints (its specs() are not resumable)");
}
}  // namespace qplan

#include <string>

#include "qplan/errors.hpp"

namespace qplan {

const std::vector<int>& SensorSpec::featuresWithRole(const std::string& role) const {
  static const std::vector<int> kNone;
  const auto it = roles.find(role);
  return it == roles.end() ? kNone : it->second;
}

const std::vector<int>& requireFeatureRole(const SensorSpec& spec, const std::string& role,
                                           int count, const std::string& consumer) {
  const std::vector<int>& indices = spec.featuresWithRole(role);
  const bool ok = count < 0 ? !indices.empty() : static_cast<int>(indices.size()) == count;
  if (!ok) {
    std::string declared;
    for (const auto& [name, features] : spec.roles)
      declared +=
          (declared.empty() ? "" : ", ") + name + " (" + std::to_string(features.size()) + ")";
    const std::string wanted =
        count < 0 ? "at least one feature" : std::to_string(count) + " feature(s)";
    throw ConfigError(consumer + " needs " + wanted + " with role '" + role +
                      "', but the sensor declares " + std::to_string(indices.size()) +
                      " (its roles: " + (declared.empty() ? "none" : declared) + ")");
  }
  for (int i : indices)
    if (i < 0 || i >= spec.features.dim())
      throw ConfigError(consumer + ": the sensor's role '" + role + "' names feature " +
                        std::to_string(i) + ", outside its " + std::to_string(spec.features.dim()) +
                        " features");
  return indices;
}

}  // namespace qplan
