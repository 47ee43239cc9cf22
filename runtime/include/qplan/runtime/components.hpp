#pragma once
// Builds the plugins a config names, Nav2-style: each section has a `plugin`
// key and that plugin's own parameters beside it.
#include <string>

#include "qplan/environment.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"

namespace qplan::app {

/// Environment from `section` (its `sensor` sub-section gives the sensor).
PluginPtr<Environment> makeEnvironment(const PluginLoader& loader, Params section);
PluginPtr<Policy> makePolicy(const PluginLoader& loader, Params section, const Environment& env,
                             std::uint64_t seed);
PluginPtr<ReplayBuffer> makeReplay(const PluginLoader& loader, Params section, int observation_dim);

/// Strips and returns `plugin`, failing with file:line when it is missing.
std::string pluginName(Params& section);

}  // namespace qplan::app
