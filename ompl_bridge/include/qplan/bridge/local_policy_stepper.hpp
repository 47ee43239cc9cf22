#pragma once
// LocalPolicyStepper (issue #4 §4): one greedy step of a learned qplan policy
// toward a sub-goal, for driving between the waypoints of a global path.
//
// It loads the policy and sensor like PolicyPlanner (the same
// PolicyPlannerConfig / policyPlannerConfigFromFile; max_steps is unused, the
// caller owns the step budget) and takes exactly PolicyPlanner's rollout step
// (policy_step_core.hpp): snap the pose, sense on the world query, mask, act
// greedily, grid::kinematicStep, si->checkMotion(current, next).
//
// Units and frames: states are in the SpaceInformation's space (SE2 or
// RealVector(2)), world frame, map units; yaw in radians. The grid has cells
// of PolicyPlannerConfig::resolution map units, cell (0, 0)'s lower corner at
// PolicyPlannerConfig::origin. The sub-goal is a world-frame point (map
// units); the sensor sees the centre of its cell.
//
// One step(current, subgoal, next):
// - the sub-goal is reached when current's cell is the sub-goal's cell:
//   ReachedSubgoal, `next` = a copy of `current` (no motion);
// - the current grid pose: current's cell and, for SE2, the nearest of the 8
//   headings (round(yaw / 45°)). R2 states carry no heading: the stepper
//   reuses the heading of the pose it returned last when current is in that
//   pose's cell (i.e. when the caller feeds `next` back), else the heading
//   toward the sub-goal cell (grid::headingToward);
// - when current is not exactly that snapped pose (off the cell centre, or an
//   SE2 yaw off the 8 headings), the step is the snap itself: `next` = the
//   snapped pose, Advanced if si->checkMotion(current, next), else Blocked;
// - else one greedy policy step. Blocked (`next` = copy of `current`) when
//   the mask allows no action or the chosen step's motion is invalid;
//   ReachedSubgoal when the new pose is in the sub-goal cell; Deadlock when the
//   new grid pose (cell and heading) was already visited since the last
//   reset() (with a memory patch: and no new cell was visited since,
//   grid::LoopDetector, grid_env's rule; `next` is still the valid new
//   state); else Advanced.
//
// Turning in place (off by default; setTurnInPlace). With it on, a step may
// instead be a 45° rotation on the spot (status Rotated; Deadlock when the
// rotated pose repeats, by the rule above):
// - before the policy step, when the sub-goal lies 90° or more off the
//   heading (2 to 6 of the 8 headings), one rotation toward it (left when it
//   lies straight behind); not while a blocked-step rotation is in progress;
// - a Blocked policy step becomes a rotation toward the sub-goal (the shorter
//   way round, left on a tie), then on in the same direction until a policy
//   step succeeds; a full turn without progress is a Deadlock;
// - SE2 rotations are checked with si->checkMotion (a rotation that fails it
//   is not taken); R2 states do not change;
// - the config's dead_end lookahead is not applied and the motion-validator
//   mask always is.
// Why the robot needs it and what it changes: docs/ompl-bridge.md,
// "LocalPolicyStepper and turning in place".
//
// So every state written to `next` with Advanced / Rotated / ReachedSubgoal /
// Deadlock is valid and the motion current -> next passed si->checkMotion.
//
// The deadlock memory (visited grid poses) is cleared by reset() and
// automatically when the sub-goal's cell differs from the previous step's.
// reset() also forgets the R2 heading and the memory patch's visited cells
// (those persist across sub-goals: the trail behind the robot, as in training).
//
// Precondition: the world (the SpaceInformation's validity checker and motion
// validator) does not change between two reset() calls. The answers of the
// masks and of the dead-end lookahead are remembered from step to step until
// reset() (policy_step_core.hpp); only the executed motion current -> next is
// checked afresh at every step. A caller whose world changes (a map update,
// a replaced checker) calls reset() after the change.
//
// Not thread safe: one stepper per thread (its buffers are per stepper; a
// LoadedPolicy shared between steppers is used by one thread at a time,
// loaded_policy.hpp). The SpaceInformation must be set up (si->setup()).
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

  /// Clears the deadlock memory, the memory patch and the R2 heading memory.
  void reset();

  /// Rotate in place when the policy is blocked (see above). Default off.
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
