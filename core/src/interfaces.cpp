// Key functions: defining each interface's destructor here puts its vtable and
// type_info in libqplan_core only, so dynamic_cast works across dlopen'ed
// plugins loaded with RTLD_LOCAL.
#include "qplan/environment.hpp"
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
Policy::~Policy() = default;
ReplayBuffer::~ReplayBuffer() = default;
}  // namespace qplan
