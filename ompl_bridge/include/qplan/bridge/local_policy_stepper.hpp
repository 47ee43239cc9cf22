#pragma once
// LocalPolicyStepper: one greedy step of a learned qplan policy toward a
// sub-goal, for driving between the waypoints of a global path: PolicyPlanner's
// rollout step (policy_step_core.hpp), with the turn-in-place recovery. Each
// status and each rule of a step: docs/ompl-bridge.md, "LocalPolicyStepper and
// turning in place".
//
// Units and frames: states are in the SpaceInformation's space (SE2 or
// RealVector(2)), world frame, map units, yaw in radians; grid cells are
// PolicyPlannerConfig::resolution map units, cell (0, 0)'s lower corner at
// PolicyPlannerConfig::origin. The sub-goal is a world-frame point; the sensor
// sees its cell's centre.
//
// Every state written to `next` with Advanced / Rotated / ReachedSubgoal /
// Deadlock is valid and the motion current -> next passed si->checkMotion.
//
// Preconditions: the SpaceInformation is set up (si->setup()), and its world
// (validity checker, motion validator) does not change between two reset()
// calls: mask and lookahead answers are remembered until reset().
//
// Not thread safe: one stepper per thread (a LoadedPolicy shared between
// steppers is used by one thread at a time, loaded_policy.hpp).
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/State.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge {

class LoadedPolicy;  // loaded_policy.hpp
namespace detail {
class PolicyStepCore;  // policy_step_core.hpp
}

enum class StepStatus {
  Advanced,        ///< moved one step (or snapped onto the grid); not at the sub-goal yet
  ReachedSubgoal,  ///< current (no motion) or the new state is in the sub-goal's cell
  Blocked,         ///< no allowed action, or the snap / chosen step's motion is invalid
  Deadlock,        ///< the new grid pose repeats one visited since the last reset()
  Rotated,         ///< turned 45° in place (turn-in-place recovery); same cell
};
const char* toString(StepStatus status);

struct StepOutcome {
  StepStatus status = StepStatus::Blocked;
  /// The grid pose of `next` (cell and heading index 0..7).
  GridPose pose;
  /// The policy's action (0 turn_left, 1 forward, 2 turn_right); -1 when no
  /// policy step was taken (reached, snap, mask blocked).
  int action = -1;
};

class LocalPolicyStepper {
 public:
  /// Loads and configures the sensor and policy plugins and the weights
  /// (LoadedPolicy::load). Throws ConfigError (also for a resolution that is
  /// not a finite value > 0) / PluginError / qplan::Error, or
  /// std::invalid_argument on an unsupported space.
  LocalPolicyStepper(ompl::base::SpaceInformationPtr si, PolicyPlannerConfig config);
  /// Uses an already loaded policy (loads nothing; see PolicyPlanner's
  /// constructor of the same form for what `config` gives). Throws like the
  /// above, or std::invalid_argument for a null `policy`.
  LocalPolicyStepper(ompl::base::SpaceInformationPtr si, std::shared_ptr<const LoadedPolicy> policy,
                     PolicyPlannerConfig config);
  ~LocalPolicyStepper();
  LocalPolicyStepper(const LocalPolicyStepper&) = delete;
  LocalPolicyStepper& operator=(const LocalPolicyStepper&) = delete;

  /// One step from `current` toward `subgoal` (world frame); writes the next
  /// state into `next` (allocated by the caller from the same
  /// SpaceInformation; it may not alias `current`).
  StepOutcome step(const ompl::base::State* current, const Eigen::Vector2d& subgoal,
                   ompl::base::State* next);

  /// Clears the deadlock memory, the memory patch, the R2 heading memory and
  /// the remembered mask and lookahead answers (call it after the world
  /// changes). The deadlock memory alone is also cleared when the sub-goal's
  /// cell changes.
  void reset();

  /// Rotate in place toward the sub-goal, and when the policy is blocked.
  /// Default off.
  void setTurnInPlace(bool on);
  bool turnInPlace() const { return turn_in_place_; }

  /// The grid cell of a world-frame point.
  GridCell cellOf(const Eigen::Vector2d& point) const;

  const PolicyPlannerConfig& config() const { return config_; }
  const ompl::base::SpaceInformationPtr& spaceInformation() const { return si_; }
  /// The stepper's observation model (configured from the policy's config).
  const grid::ObservationModel& observationModel() const;

 private:
  ompl::base::SpaceInformationPtr si_;
  PolicyPlannerConfig config_;
  SpaceKind kind_;
  std::unique_ptr<detail::PolicyStepCore> core_;
  Rng rng_;
  grid::LoopDetector seen_;
  std::optional<GridCell> seen_subgoal_;
  std::optional<GridPose> last_pose_;
  bool turn_in_place_ = false;
  int spin_direction_ = 0;  // +1 / -1 while a turn-in-place recovery runs
};

}  // namespace qplan::bridge
