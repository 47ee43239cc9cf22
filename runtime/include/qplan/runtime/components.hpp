#pragma once
// Builds the plugins a config names, Nav2-style: each section has a `plugin`
// key and that plugin's own parameters beside it.
#include <string>

#include "qplan/environment.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"

namespace qplan::runtime {

/// Which file a plugin of a run came from, for the run's outputs.
struct LoadedPlugin {
  std::string role;    // config section: "environment", "environment.sensor",
                       // "environment.augmenters[i]", "policy", "replay"
  PluginInfo info;     // name, kind, version, ABI, interface hash, resolved path
  std::string sha256;  // of the file when it was loaded (sha256.hpp)
};
using LoadedPlugins = std::vector<LoadedPlugin>;

/// Environment from `section` (its `sensor` sub-section gives the sensor; a
/// grid environment loads the feature augmenters of its `augmenters` list
/// from the default search path and they are recorded too).
/// Each function appends what it loaded to `loaded` when given, and warns on
/// stderr (once per name) when the file used shadows another of the same name.
PluginPtr<Environment> makeEnvironment(const PluginLoader& loader, Params section,
                                       LoadedPlugins* loaded = nullptr);
PluginPtr<Policy> makePolicy(const PluginLoader& loader, Params section, const Environment& env,
                             std::uint64_t seed, LoadedPlugins* loaded = nullptr);
PluginPtr<ReplayBuffer> makeReplay(const PluginLoader& loader, Params section, int observation_dim,
                                   LoadedPlugins* loaded = nullptr);

/// `loaded` as a JSON array text: [{"role", "name", "kind", "version", "abi",
/// "interface_hash", "path"}, ...], with "sha256" too when `with_sha256`
/// (summary.json and eval --json; run.json leaves it out, so that a rebuilt
/// plugin of the same version still resumes a run).
std::string toJson(const LoadedPlugins& loaded, bool with_sha256 = false);

}  // namespace qplan::runtime
