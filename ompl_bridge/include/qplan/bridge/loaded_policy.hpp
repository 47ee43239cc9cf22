#pragma once
// LoadedPolicy: a learned qplan policy loaded once (the sensor plugin, the
// feature augmenter plugins, the observation model's configuration, the policy
// plugin and its weights) and shared by any number of PolicyPlanner,
// LocalPolicyStepper and HybridPlanner objects, so that building a planner per
// task loads no plugin and reads no weights file (docs/ompl-bridge.md, "One
// loaded policy, many planners").
//
// Ownership: immutable after load(), held by std::shared_ptr<const
// LoadedPolicy>. The sensor and the feature augmenters (const, re-entrant by
// contract) and the policy with its weights are shared; every planner takes
// its own grid::ObservationModel from makeObservationModel(), so per-rollout
// state (visited cells, observation and mask buffers) is the planner's.
//
// Threading rule: Policy::act is not declared thread safe, so planners sharing
// one LoadedPolicy must not solve or step concurrently (one thread at a time,
// any thread). To plan in parallel, load one LoadedPolicy per thread.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qplan/action_mask.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/rng.hpp"
#include "qplan/sensor.hpp"

namespace qplan::bridge {

class LoadedPolicy {
 public:
  /// A plugin file the policy uses, for provenance records (summary.json).
  struct Plugin {
    std::string role;  ///< "environment.sensor", "environment.augmenters[i]" or "policy", as `qplan
                       ///< train` names them
    PluginInfo info;   ///< name, kind, version, ABI, interface hash, resolved path
  };

  /// Loads and configures the sensor (config.environment.sensor), the
  /// feature augmenters (config.environment.augmenters), the
  /// observation model (config.environment, the same code as grid_env) and
  /// the policy (config.policy, configured with config.seed) with its weights
  /// (config.weights_path; may be empty only for a policy whose
  /// specs().needs_weights is false, such as a classical controller), from
  /// config.plugin_search_path (empty: the default path). The other fields
  /// of `config` are the planners' and are not read. `owner` prefixes errors
  /// (and the weights path those of the weights). Throws ConfigError (no
  /// weights path for a policy that needs weights, a bad key of either
  /// section), PluginError, FileFormatError / Error (the weights).
  static std::shared_ptr<const LoadedPolicy> load(const PolicyPlannerConfig& config,
                                                  const std::string& owner = "LoadedPolicy");
  ~LoadedPolicy();
  LoadedPolicy(const LoadedPolicy&) = delete;
  LoadedPolicy& operator=(const LoadedPolicy&) = delete;

  /// A new observation model for one planner: the loaded configuration over
  /// the shared sensor and augmenters, with fresh per-rollout state. Cheap
  /// (no plugin, no file but the configured ones' paths).
  grid::ObservationModel makeObservationModel() const;
  /// The configuration as loaded (spaces, masks, memory patch), for
  /// inspection; it never observes.
  const grid::ObservationModel& observationModel() const { return prototype_; }

  /// The policy's greedy action for `observation` under `mask`. Not thread
  /// safe (see the threading rule above).
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          Rng& rng) const;

  /// The sections, files and seed it was loaded from.
  const Params& policySection() const { return policy_section_; }
  const Params& environmentSection() const { return environment_section_; }
  const std::string& weightsPath() const { return weights_path_; }
  const std::string& configPath() const { return config_path_; }
  const std::vector<std::string>& pluginSearchPath() const { return search_path_; }
  /// Sets config's policy, environment, weights_path, policy_config_path and
  /// plugin_search_path to the ones this policy was loaded from.
  void describeIn(PolicyPlannerConfig& config) const;
  /// The sensor's, the feature augmenters' and the policy's plugin files, in
  /// that order (objects made in-process have none and are left out).
  const std::vector<Plugin>& plugins() const { return plugins_; }
  /// The policy's specs (PolicySpecs::kernel_instruction_set for records).
  PolicySpecs specs() const { return policy_->specs(); }

 private:
  LoadedPolicy() = default;

  Params policy_section_, environment_section_;
  std::string weights_path_, config_path_;
  std::vector<std::string> search_path_;
  std::shared_ptr<const Sensor> sensor_;
  grid::FeatureAugmenters augmenters_;
  grid::ObservationModel prototype_;
  PluginPtr<Policy> policy_;
  std::vector<Plugin> plugins_;
};

}  // namespace qplan::bridge
