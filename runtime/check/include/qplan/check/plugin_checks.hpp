#pragma once
// The plugin conformance checks, as a library: what every plugin of a kind
// must do, whatever it computes. In the spirit of Gymnasium's check_env.
// `qplan check-plugin NAME|PATH.so` runs them from the command line, and the
// GoogleTest conformance suite (tests/plugin/test_conformance.cpp) drives the
// same checks for every plugin the build produces.
//
// The checks use only the interface headers and load plugins through
// PluginLoader, exactly as `qplan train` does. They need no test framework.
#include <functional>
#include <string>
#include <vector>

#include "qplan/plugin_loader.hpp"

namespace qplan::check {

enum class Status { Pass, Fail, Skip };
/// "PASS", "FAIL" or "SKIP".
const char* toString(Status status);

struct CheckResult {
  Status status = Status::Pass;
  /// Fail: what went wrong (the first few failures, then how many more).
  /// Skip: why the check does not apply. Pass: empty.
  std::string message;
};

/// The plugin a check runs on.
struct PluginUnderTest {
  /// A name looked up on `loader`'s search path, or a path to a plugin file
  /// (see isPluginPath()), opened directly.
  std::string plugin;
  /// "key=value" assignments (Params::applyOverride syntax) for its params.
  /// Environments: keys under `sensor.` configure the sensor they are given
  /// (`sensor.plugin`, default sector3) instead of the environment.
  /// Replay buffers: `capacity` defaults to kDefaultReplayCapacity.
  std::vector<std::string> overrides;
  /// Finds `plugin` when it is a name, and the helper plugins some checks
  /// need (grid_env for sensors, the sensor for environments).
  const PluginLoader* loader = nullptr;
};

/// Small, so that the replay checks overwrite and cover the whole buffer.
inline constexpr int kDefaultReplayCapacity = 16;
/// The sensor an environment is checked with unless `sensor.plugin` is set.
inline constexpr const char* kDefaultEnvironmentSensor = "sector3";

struct Check {
  std::string name;         // CamelCase, unique within its kind
  std::string description;  // one line
  /// Runs the check; never throws (an escaping exception is a failure).
  std::function<CheckResult(const PluginUnderTest&)> run;
};

/// True when `plugin` names a file: it contains '/' or ends in ".so".
bool isPluginPath(const std::string& plugin);

/// The kinds that have checks: sensor, environment, policy, replay_buffer.
std::vector<std::string> checkedKinds();

/// The checks of `kind`, in the order they should run. Throws
/// std::invalid_argument for a kind without checks.
const std::vector<Check>& checksFor(const std::string& kind);

/// Creates and configures the plugin once, as the checks will, and lets any
/// PluginError or ConfigError escape: lets a caller tell "cannot be loaded or
/// configured with these overrides" apart from "fails its checks".
void preflight(const std::string& kind, const PluginUnderTest& plugin);

/// Creates the plugin and configures it once on `params`, its own section
/// (plugin.overrides are not applied to it), in the contexts the checks use:
/// an environment gets the sensor of plugin.overrides (`sensor.plugin`,
/// default kDefaultEnvironmentSensor, on its defaults), a policy a
/// 5-feature, 3-action context (seed 1), a replay buffer 4-feature
/// observations. Lets any error escape; `qplan plugins --params` reads what
/// the plugin read from `params` (Params::recordReads).
void configureOn(const std::string& kind, const PluginUnderTest& plugin, Params& params);

/// Whether "no allocation" checks can count heap allocations in this process
/// (false under sanitizers, which own malloc); they skip otherwise.
bool allocationCountingAvailable();

}  // namespace qplan::check
