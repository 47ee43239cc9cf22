#pragma once
// Internal: the greedy policy step shared by PolicyPlanner and
// LocalPolicyStepper. Not a stable API. Where its lattice-step answers come
// from (the grid on a world built from one, else si.checkMotion, memoised):
// docs/ompl-bridge.md, "PolicyPlanner"; the step itself: docs/architecture.md,
// "One planning query".
//
// Frames and units: world-frame map units; the grid has cells of
// PolicyPlannerConfig::resolution map units with cell (0, 0)'s lower corner at
// PolicyPlannerConfig::origin; headings are the 8 grid headings (k * 45°).
//
// Precondition: a query is what lies between two beginQuery() calls, and the
// world must not change within one (answers are memoised per query). Nothing
// allocates per step once a query of the same size has run
// (tests/bridge/test_policy_fast_path.cpp).
//
// Not thread safe (the observation buffers are reused; the policy is a
// LoadedPolicy, shared under its threading rule, loaded_policy.hpp).
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/grid/pose_table.hpp"
#include "qplan/plugin.hpp"
#include "qplan/policy.hpp"
#include "qplan/rng.hpp"
#include "qplan/sensor.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan::bridge::detail {

/// The cell of a world-frame point on the grid (resolution, origin).
GridCell cellOf(const PolicyPlannerConfig& c, double x, double y);
/// The centre of a grid cell, world frame.
Eigen::Vector2d cellCentre(const PolicyPlannerConfig& c, GridCell cell);
/// A grid pose as a world-frame pose (cell centre, heading * 45°).
Pose2D worldPose(const PolicyPlannerConfig& c, const GridPose& p);

/// How one greedy step ended.
enum class GreedyStep { Ok, MaskBlocked, InvalidMotion };

/// A planner's own observation model over a (shared) LoadedPolicy, and the
/// sensor's world query.
class PolicyStepCore {
 public:
  PolicyStepCore();
  ~PolicyStepCore();
  PolicyStepCore(const PolicyStepCore&) = delete;
  PolicyStepCore& operator=(const PolicyStepCore&) = delete;

  /// LoadedPolicy::load(config, owner), then use() it: replaces the loaded
  /// policy only on success. Throws ConfigError / PluginError / Error.
  void load(const PolicyPlannerConfig& config, const std::string& owner);
  /// Uses `policy` (non-null) and takes a fresh observation model from it.
  void use(std::shared_ptr<const LoadedPolicy> policy);
  const std::shared_ptr<const LoadedPolicy>& loadedPolicy() const { return policy_; }

  const grid::ObservationModel& observationModel() const { return observation_; }

  /// The world the sensor reads: config.world, else an FclWorldQuery over the
  /// SpaceInformation's FclValidityChecker's world (built on the first call,
  /// with the resolution of that call, and cached). `owner` names the
  /// caller in the error (a C string: called at every step, allocates nothing).
  const WorldQuery& worldQuery(const PolicyPlannerConfig& config,
                               const ompl::base::SpaceInformation& si, const char* owner);

  /// Starts a query: forgets the memoised lattice-step and lookahead answers.
  void beginQuery();

  /// Forgets the visited cells of the memory patch (a new rollout / run).
  void resetMemory() { observation_.resetEpisode(); }
  /// Marks a cell visited (no-op without a memory patch). step() marks the
  /// pose it senses from; callers mark each pose they move to, so that the
  /// memory stamp of LoopDetector counts it.
  void markVisited(GridCell cell) { observation_.markVisited(cell); }
  /// Cells visited since resetMemory() (0 without a memory patch).
  std::int64_t visitedCellCount() const { return observation_.visitedCellCount(); }

  /// Whether the motion from `from_state` (the state of lattice pose `from`)
  /// to `to_state` (of `to`) is valid: from the grid when both states are
  /// exactly their poses' lattice states and `to` is a neighbour of `from`
  /// (or its cell) on a grid world (see the top of this file), else
  /// si.checkMotion. Not counted in the validator's collision checks.
  bool checkMotion(const PolicyPlannerConfig& config, const ompl::base::SpaceInformation& si,
                   SpaceKind kind, const GridPose& from, const ompl::base::State* from_state,
                   const GridPose& to, const ompl::base::State* to_state);

  /// One greedy step from `pose` (whose state is `current`) toward
  /// `goal_point`: the observation model observes on `world` with
  /// the lattice-step answers (the grid's or checkMotion's) deciding whether a step is free (plus
  /// the motion-validator mask when config.motion_validator_mask or `force_motion_validator_mask`;
  /// the dead-end lookahead unless `skip_dead_end`), the policy acts greedily, grid::kinematicStep
  /// and checkMotion(pose, current, next pose, next). Writes the next pose and its state (on
  /// InvalidMotion `next` holds the rejected state; on MaskBlocked it is
  /// unspecified).
  GreedyStep step(const PolicyPlannerConfig& config, const ompl::base::SpaceInformation& si,
                  SpaceKind kind, const WorldQuery& world, const GridPose& pose,
                  const ompl::base::State* current, const Eigen::Vector2d& goal_point, Rng& rng,
                  ompl::base::State* next, GridPose* next_pose, int* action = nullptr,
                  bool skip_dead_end = false, bool force_motion_validator_mask = false);

 private:
  /// Picks the grid or the motion-validator path for si's validator (again
  /// only when the validator or the config's lattice changed).
  void resolveLattice(const PolicyPlannerConfig& config, const ompl::base::SpaceInformation& si);
  bool latticeStepFree(const PolicyPlannerConfig& config, const ompl::base::SpaceInformation& si,
                       SpaceKind kind, const GridPose& p, int action);
  bool gridStepFree(const GridPose& from, const GridPose& to) const;
  static bool isLatticeState(const PolicyPlannerConfig& config, SpaceKind kind,
                             const GridPose& pose, const ompl::base::State* state);
  void freeScratch();

  std::shared_ptr<const LoadedPolicy> policy_;
  grid::ObservationModel observation_;
  std::shared_ptr<const WorldQuery> fcl_query_;
  std::shared_ptr<const ompl::base::StateValidityChecker> query_checker_;

  ompl::base::MotionValidatorPtr resolved_validator_;  // held: grid_ lives in its world
  double resolved_resolution_ = 0.0;
  Eigen::Vector2d resolved_origin_{0.0, 0.0};
  const GridMap* grid_ = nullptr;  // the grid path's grid (owned by the validator's world)
  CornerCutting grid_rule_ = CornerCutting::Forbid;

  grid::PoseTable step_memo_;  // motion-validator path: answers per pose and action
  grid::LookaheadMemo lookahead_;
  std::optional<GridCell> lookahead_goal_;
  ompl::base::StateSpacePtr scratch_space_;  // owns the two scratch states
  ompl::base::State* from_ = nullptr;
  ompl::base::State* to_ = nullptr;
};

}  // namespace qplan::bridge::detail
