#include "qplan/runtime/components.hpp"

#include <cstdio>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <set>

#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/runtime/sha256.hpp"

namespace qplan::runtime {

namespace {
/// Prefixes load errors with the config location that named the plugin.
template <class Fn>
auto withLocation(Params& section, Fn&& fn) {
  try {
    return fn();
  } catch (const PluginError& e) {
    const std::string where = section.locationOf("plugin");
    if (dynamic_cast<const PluginConfigureError*>(&e)) throw;
    throwPluginErrorLike(e, where + ": " + section.path() + ".plugin: " + e.what());
  }
}
/// Warns once per process and name when the file a name resolves to shadows
/// other files of that name (typically QPLAN_PLUGIN_PATH over a built-in).
void warnIfShadowing(const PluginLoader& loader, const std::string& name) {
  const auto files = loader.filesNamed(name);
  if (files.size() < 2) return;
  static std::mutex mutex;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(mutex);
  if (!warned.insert(name + "\n" + files.front()).second) return;
  std::string others;
  for (std::size_t i = 1; i < files.size(); ++i) others += (i > 1 ? ", " : "") + files[i];
  std::fprintf(stderr, "qplan: warning: plugin '%s' is loaded from %s, which shadows %s\n",
               name.c_str(), files.front().c_str(), others.c_str());
}

/// Creates plugin `name` of `Interface` for config `section`, recording it.
template <class Interface>
PluginPtr<Interface> load(const PluginLoader& loader, Params& section, const std::string& name,
                          const std::string& role, LoadedPlugins* loaded) {
  auto object = withLocation(section, [&] { return loader.create<Interface>(name); });
  warnIfShadowing(loader, name);
  if (loaded)
    if (auto info = PluginLoader::provenance(object)) {
      std::string sha256 = sha256OfFile(info->path);
      loaded->push_back({role, std::move(*info), std::move(sha256)});
    }
  return object;
}

/// configurePlugin, with a std::bad_alloc (a size the plugin did not check
/// against qplan::memoryLimitBytes()) reported as a ConfigError naming the
/// section, not as a plugin error.
template <class Fn>
void configureSection(const std::string& name, Params& section, Fn&& configure) {
  configurePlugin(name, section, [&] {
    try {
      configure();
    } catch (const std::bad_alloc&) {
      throw ConfigError(section.location() + ": " + section.path() + ": plugin '" + name +
                        "' could not allocate the memory these settings need (std::bad_alloc); "
                        "reduce the sizes in this section");
    }
  });
}

}  // namespace

PluginPtr<Environment> makeEnvironment(const PluginLoader& loader, Params section,
                                       LoadedPlugins* loaded) {
  const std::string name = pluginNameOf(section);
  Params sensor_section = section.child("sensor");
  const std::string sensor_name = pluginNameOf(sensor_section);
  auto sensor = load<Sensor>(loader, sensor_section, sensor_name, "environment.sensor", loaded);
  configureSection(sensor_name, sensor_section, [&] { sensor->configure(sensor_section); });
  auto env = load<Environment>(loader, section, name, "environment", loaded);
  configureSection(name, section, [&] { env->configure(section, std::move(sensor)); });
  const int actions = env->actionSpace().n;
  if (actions < 1 || actions > ActionMask::kMaxActions)
    throw PluginError("environment '" + name + "' (" + section.location() + ") has " +
                      std::to_string(actions) + " actions; qplan's ActionMask holds 1 to " +
                      std::to_string(ActionMask::kMaxActions));
  // The feature augmenters a grid environment loaded for its observations.
  if (const grid::FeatureAugmenters* augmenters = grid::featureAugmentersOf(*env))
    for (std::size_t i = 0; i < augmenters->size(); ++i) {
      const grid::LoadedFeatureAugmenter& a = (*augmenters)[i];
      warnIfShadowing(loader, a.name);
      if (loaded)
        if (auto info = PluginLoader::libraryInfo(a.library.get())) {
          std::string sha256 = sha256OfFile(info->path);
          loaded->push_back({"environment.augmenters[" + std::to_string(i) + "]", std::move(*info),
                             std::move(sha256)});
        }
    }
  return env;
}

PluginPtr<Policy> makePolicy(const PluginLoader& loader, Params section, const Environment& env,
                             std::uint64_t seed, LoadedPlugins* loaded) {
  const std::string name = pluginNameOf(section);
  auto policy = load<Policy>(loader, section, name, "policy", loaded);
  const PolicyContext context{env.observationSpace(), env.actionSpace(), seed, &env};
  configureSection(name, section, [&] { policy->configure(section, context); });
  return policy;
}

PluginPtr<ReplayBuffer> makeReplay(const PluginLoader& loader, Params section, int observation_dim,
                                   LoadedPlugins* loaded) {
  const std::string name = pluginNameOf(section);
  auto replay = load<ReplayBuffer>(loader, section, name, "replay", loaded);
  configureSection(name, section, [&] { replay->configure(section, observation_dim); });
  return replay;
}

std::string toJson(const LoadedPlugins& loaded, bool with_sha256) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : loaded) {
    nlohmann::json entry{{"role", p.role},
                         {"name", p.info.name},
                         {"kind", p.info.kind},
                         {"version", p.info.version},
                         {"abi", p.info.abi_version},
                         {"interface_hash", p.info.interface_hash},
                         {"path", p.info.path}};
    if (with_sha256) entry["sha256"] = p.sha256;
    list.push_back(std::move(entry));
  }
  return list.dump();
}

}  // namespace qplan::runtime
