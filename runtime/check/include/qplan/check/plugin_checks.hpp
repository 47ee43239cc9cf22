#pragma once
// The plugin conformance checks, as a library: what every plugin of a kind
// must do, whatever it computes. In the spirit of Gymnasium's check_env.
// `qplan check-plugin NAME|PATH.so` runs them from the command line, and the
// GoogleTest conformance suite (tests/runtime/test_conformance.cpp) drives the
// same checks for every plugin the build produces.
//
// The checks use only the interface headers and load plugins through
// PluginLoader, exactly as `qplan train` does. They need no test framework.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "qplan/params.hpp"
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
  /// "key=value" assignments (Params::applyOverride syntax) for its params,
  /// applied over `params`. Environments: keys under `sensor.` configure the
  /// sensor they are given (`sensor.plugin`, default sector3) instead of the
  /// environment. Replay buffers: `capacity` defaults to kDefaultReplayCapacity.
  std::vector<std::string> overrides;
  /// Finds `plugin` when it is a name, and the helper plugins some checks
  /// need (grid_env for sensors, the sensor for environments, both for
  /// feature augmenters).
  const PluginLoader* loader = nullptr;
  /// The params before the overrides: empty, or the plugin's section of a
  /// run config (configSectionFor), whose values keep their file and line.
  /// An environment's `sensor` sub-section configures its sensor.
  Params params{"check-plugin params"};
};

/// A plugin to check, found and read: its descriptor's info and what the
/// checks take.
struct ResolvedPlugin {
  PluginInfo info;
  PluginUnderTest target;
};
/// Finds `plugin` (a file, made absolute, or a name on `loader`'s path; the
/// loader must outlive the result) and reads its descriptor. Its params are
/// `config_path`'s section for it (configSectionFor) when that is not empty.
/// Throws PluginError when it cannot be read or its kind has no checks, and
/// ConfigError for the config.
ResolvedPlugin resolvePlugin(const std::string& plugin, std::vector<std::string> overrides,
                             const std::string& config_path, const PluginLoader& loader);

/// The section of the run config at `config_path` that configures a plugin of
/// `kind` named `name`, as `qplan train` reads it (runtime/src/components.cpp),
/// without its `plugin` key: `environment.sensor` for a sensor, `environment`
/// for an environment (its `sensor` section included), `policy`, `replay`, and
/// for a feature augmenter its entry in `environment.augmenters`.
/// Throws ConfigError naming the file and key when the section is missing or
/// names another plugin, and the config's own errors (unreadable file, bad YAML).
Params configSectionFor(const std::string& kind, const std::string& name,
                        const std::string& config_path);

/// The dotted path of that section ("environment.sensor", ...).
std::string configSectionPath(const std::string& kind);

/// A parameter the checks set because neither `params` nor the overrides do.
struct InjectedParam {
  std::string assignment;  // "capacity=16", "sensor.plugin=sector3"
  std::string why;         // one line
};
/// What the checks of `kind` inject for `plugin` (printed by check-plugin).
std::vector<InjectedParam> injectedParams(const std::string& kind, const PluginUnderTest& plugin);

/// Small, so that the replay checks overwrite and cover the whole buffer.
inline constexpr int kDefaultReplayCapacity = 16;
/// The sensor an environment is checked with unless `sensor.plugin` is set,
/// and the one feature augmenters observe with.
inline constexpr const char* kDefaultEnvironmentSensor = "sector3";

struct Check {
  std::string name;         // CamelCase, unique within its kind
  std::string description;  // one line
  /// Runs the check; never throws (an escaping exception is a failure).
  std::function<CheckResult(const PluginUnderTest&)> run;
  /// Counts heap allocations: it needs an installed AllocationCounter and
  /// skips without one. `qplan check-plugin` runs it in the allocation
  /// checker executable (kAllocationChecker), never in the qplan binary.
  bool counts_allocations = false;
};

/// The check of `kind` named `name`; throws std::invalid_argument naming
/// the kind's checks when there is none.
const Check& checkNamed(const std::string& kind, const std::string& name);

/// True when `plugin` names a file: it contains '/' or ends in ".so".
bool isPluginPath(const std::string& plugin);

/// The kinds that have checks: sensor, environment, policy, replay_buffer,
/// feature_augmenter.
std::vector<std::string> checkedKinds();

/// The checks of `kind`, in the order they should run. Throws
/// std::invalid_argument for a kind without checks.
const std::vector<Check>& checksFor(const std::string& kind);

/// Creates and configures the plugin once, as the checks will, and lets any
/// PluginError or ConfigError escape: lets a caller tell "cannot be loaded or
/// configured with these overrides" apart from "fails its checks".
void preflight(const std::string& kind, const PluginUnderTest& plugin);

/// How the "no allocation" checks count heap allocations. Only an executable
/// that links qplan_alloc_counter can count (it interposes malloc for the
/// whole process): the allocation checker and the test binaries install it,
/// with qplan/check/allocation_counter.hpp's countedAllocations and
/// setCountingAllocations. The qplan binary installs none.
struct AllocationCounter {
  std::size_t (*count)() = nullptr;  // allocations counted so far
  void (*set_counting)(bool on) = nullptr;
};
/// Call before any check runs (a static initialiser will do).
void installAllocationCounter(AllocationCounter counter);
/// Creates the plugin and configures it once on `params`, its own section
/// (plugin.overrides are not applied to it), in the contexts the checks use:
/// an environment gets the sensor of plugin.overrides (`sensor.plugin`,
/// default kDefaultEnvironmentSensor, on its defaults), a policy a
/// 5-feature, 3-action context (seed 1), a replay buffer 4-feature
/// observations, a feature augmenter nothing more. Lets any error escape; `qplan plugins --params`
/// reads what the plugin read from `params` (Params::recordReads).
void configureOn(const std::string& kind, const PluginUnderTest& plugin, Params& params);

/// Whether "no allocation" checks can count heap allocations in this process
/// (a counter is installed); they skip otherwise.
bool allocationCountingAvailable();

/// The executable that runs the checks with counts_allocations for `qplan
/// check-plugin`, installed beside qplan (bin/). Its command line:
///   qplan_check_allocations PLUGIN CHECK [--config FILE] [--set KEY=VALUE]...
///                           [--report-fd N]
/// prints "STATUS CHECK[: message]" (exit 0 pass or skip, 5 fail), or with
/// --report-fd writes encodeResult() of the result to descriptor N.
inline constexpr const char* kAllocationChecker = "qplan_check_allocations";

/// A CheckResult as bytes for a pipe between processes, and back. decode
/// returns false when `bytes` is not a complete encoded result.
std::string encodeResult(const CheckResult& result);
bool decodeResult(const std::string& bytes, CheckResult& result);

}  // namespace qplan::check
