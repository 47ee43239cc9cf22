#pragma once
// PolicyPlanner: an ompl::base::Planner that rolls out a learned qplan policy
// on the grid motion model (qplan/grid/motion.hpp), observing through
// grid::ObservationModel exactly what grid_env showed the policy in training.
// One query step by step: docs/architecture.md, "One planning query"; where
// the lattice-step answers come from: docs/ompl-bridge.md, "PolicyPlanner".
//
// Statuses: EXACT_SOLUTION when the goal region is satisfied; otherwise the
// path prefix ending at the state closest to the goal is added as approximate,
// with APPROXIMATE_SOLUTION (invalid motion, all-blocked mask, deadlock,
// max_steps: lastRolloutEnd() says which) or TIMEOUT (the termination
// condition fired). The goal must be a GoalSampleableRegion: the sensor needs
// a goal point, the first goal sample (snapped to its cell centre).
//
// Units and frames: states in the SpaceInformation's space (SE2 or R2), world
// frame, map units, yaw in radians; grid cells of `resolution` map units,
// cell (0, 0)'s lower corner at `origin` (PolicyPlannerConfig). The sensor
// reads PolicyPlannerConfig::world, else an FclWorldQuery over the
// SpaceInformation's FclValidityChecker's world. Not thread safe (a shared
// LoadedPolicy: one thread at a time, loaded_policy.hpp).
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/StateValidityChecker.h>

#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/policy.hpp"
#include "qplan/sensor.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan::bridge {

class LoadedPolicy;  // loaded_policy.hpp
namespace detail {
class PolicyStepCore;  // policy_step_core.hpp
}

struct PolicyPlannerConfig {
  /// The training config's `policy` section (needs `plugin`).
  Params policy;
  /// The training config's `environment` section: its `sensor` sub-section
  /// (needs `plugin`) and the observation keys grid::ObservationModel reads
  /// (`mask`, `dead_end_lookahead`, `rules_file`, `memory_patch_radius`), so
  /// the policy observes exactly what it observed in training. Other keys
  /// (the task generator's, the reward's) are ignored.
  Params environment;
  /// Weights saved by the policy plugin (Policy::load).
  std::string weights_path;
  /// Path of the config the sections came from (reported by the
  /// `policy_config` param; informational when the sections were built in code).
  std::string policy_config_path;
  /// Rollout step limit (grid steps): environment.max_steps of the config
  /// as used (policyPlannerConfigFromFile), or set in code; setup() refuses
  /// a value below 1, so it has no default of its own.
  int max_steps = 0;
  /// Grid cell size in map units (the step size of an axis step) and the grid
  /// origin in the world frame.
  double resolution = 1.0;
  Eigen::Vector2d origin{0.0, 0.0};
  /// AND the motion-validator mask in, on top of the training masks (a
  /// planning-time safety net; `mask: motion_valid` in `environment` does the
  /// same through the observation model).
  bool motion_validator_mask = false;
  /// The world the sensor reads; null = the SpaceInformation's FclValidityChecker's.
  std::shared_ptr<const WorldQuery> world;
  /// Plugin search path; empty = PluginLoader's default.
  std::vector<std::string> plugin_search_path;
  /// Seed handed to the policy's configure (greedy acting never draws).
  std::uint64_t seed = 0;
};

/// Reads a qplan training config (loadConfigFile), normally the config as
/// used (a run folder's config.yaml): its `policy` and `environment` sections
/// and `environment.max_steps`, which must be there (ConfigError naming the
/// file and key otherwise: no second default is guessed). The
/// observation keys are validated when a planner loads the config, by the
/// same grid::ObservationModel code as in training (ConfigError naming the
/// file and key).
PolicyPlannerConfig policyPlannerConfigFromFile(const std::string& config_path,
                                                const std::string& weights_path,
                                                double resolution = 1.0);

/// How the last rollout ended.
enum class RolloutEnd { None, Goal, InvalidMotion, MaskBlocked, Deadlock, MaxSteps, Terminated };
const char* toString(RolloutEnd end);

class PolicyPlanner : public ompl::base::Planner {
 public:
  /// Loads and configures the sensor and policy plugins and the weights
  /// (LoadedPolicy::load). Throws ConfigError / PluginError / qplan::Error on
  /// failure.
  PolicyPlanner(const ompl::base::SpaceInformationPtr& si, PolicyPlannerConfig config);
  /// Uses an already loaded policy (shared with other planners under its
  /// threading rule, loaded_policy.hpp): loads nothing. `config` gives the
  /// rollout (max_steps, resolution, origin, motion_validator_mask, world,
  /// seed); its policy, environment, weights_path, policy_config_path and
  /// plugin_search_path are replaced by the LoadedPolicy's. Throws
  /// std::invalid_argument for a null `policy`.
  PolicyPlanner(const ompl::base::SpaceInformationPtr& si,
                std::shared_ptr<const LoadedPolicy> policy, PolicyPlannerConfig config);
  ~PolicyPlanner() override;

  using ompl::base::Planner::solve;  // solve(double seconds) etc.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;

  /// Params (also declared as OMPL params). Setting the config or weights
  /// path loads a new LoadedPolicy for this planner alone (throws on
  /// failure); setup() throws ConfigError naming step_size or max_steps when
  /// step_size is not a finite value > 0 or max_steps < 1.
  void setPolicyConfig(const std::string& path);
  const std::string& policyConfig() const { return config_.policy_config_path; }
  void setWeights(const std::string& path);
  const std::string& weights() const { return config_.weights_path; }
  void setMaxSteps(int steps) { config_.max_steps = steps; }
  int maxSteps() const { return config_.max_steps; }
  void setStepSize(double resolution) { config_.resolution = resolution; }
  double stepSize() const { return config_.resolution; }

  /// This planner's observation model (configured from the policy's config).
  const grid::ObservationModel& observationModel() const;
  /// The loaded policy this planner acts with.
  const std::shared_ptr<const LoadedPolicy>& loadedPolicy() const;

  /// The last rollout: how it ended and its grid poses (snapped start first).
  RolloutEnd lastRolloutEnd() const { return last_end_; }
  const std::vector<GridPose>& lastRollout() const { return last_poses_; }

 private:
  void declareParams();
  void loadPlugins();
  const WorldQuery& worldQuery();

  PolicyPlannerConfig config_;
  std::unique_ptr<detail::PolicyStepCore> core_;
  RolloutEnd last_end_ = RolloutEnd::None;
  std::vector<GridPose> last_poses_;
  std::vector<GridPose> path_poses_;  // the path's lattice states after the start
  grid::LoopDetector loops_;
};

}  // namespace qplan::bridge
