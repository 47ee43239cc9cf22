#include "qplan/runtime/components.hpp"

namespace qplan::app {

std::string pluginName(Params& section) {
  const std::string name = section.getString("plugin");
  if (name.empty()) section.fail("plugin", "expected a plugin name");
  return name;
}

namespace {
/// Prefixes load errors with the config location that named the plugin.
template <class Fn>
auto withLocation(Params& section, Fn&& fn) {
  try {
    return fn();
  } catch (const PluginError& e) {
    const std::string where = section.node()->find("plugin")
                                  ? section.node()->find("plugin")->location()
                                  : section.location();
    const std::string message = where + ": " + section.path() + ".plugin: " + e.what();
    if (dynamic_cast<const PluginNotFoundError*>(&e)) throw PluginNotFoundError(message);
    if (dynamic_cast<const PluginKindError*>(&e)) throw PluginKindError(message);
    if (dynamic_cast<const PluginAbiError*>(&e)) throw PluginAbiError(message);
    if (dynamic_cast<const PluginSymbolError*>(&e)) throw PluginSymbolError(message);
    if (dynamic_cast<const PluginConfigureError*>(&e)) throw;
    throw PluginError(message);
  }
}
}  // namespace

PluginPtr<Environment> makeEnvironment(const PluginLoader& loader, Params section) {
  const std::string name = pluginName(section);
  Params sensor_section = section.child("sensor");
  const std::string sensor_name = pluginName(sensor_section);
  auto sensor = withLocation(sensor_section, [&] { return loader.create<Sensor>(sensor_name); });
  configurePlugin(sensor_name, sensor_section, [&] { sensor->configure(sensor_section); });
  auto env = withLocation(section, [&] { return loader.create<Environment>(name); });
  configurePlugin(name, section, [&] { env->configure(section, std::move(sensor)); });
  return env;
}

PluginPtr<Policy> makePolicy(const PluginLoader& loader, Params section, const Environment& env,
                             std::uint64_t seed) {
  const std::string name = pluginName(section);
  auto policy = withLocation(section, [&] { return loader.create<Policy>(name); });
  const PolicyContext context{env.observationSpace(), env.actionSpace(), seed};
  configurePlugin(name, section, [&] { policy->configure(section, context); });
  return policy;
}

PluginPtr<ReplayBuffer> makeReplay(const PluginLoader& loader, Params section,
                                   int observation_dim) {
  const std::string name = pluginName(section);
  auto replay = withLocation(section, [&] { return loader.create<ReplayBuffer>(name); });
  configurePlugin(name, section, [&] { replay->configure(section, observation_dim); });
  return replay;
}

}  // namespace qplan::app
