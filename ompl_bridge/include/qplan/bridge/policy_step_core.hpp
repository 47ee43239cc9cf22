#pragma once
// Internal: the greedy policy step shared by PolicyPlanner and
// LocalPolicyStepper (issue #4 §3, §4). Not a stable API.
//
// Frames and units: world-frame map units; the grid has cells of
// PolicyPlannerConfig::resolution map units with cell (0, 0)'s lower corner at
// PolicyPlannerConfig::origin; headings are the 8 grid headings (k * 45°).
//
// Not thread safe (the observation buffers are reused; the policy is a
// LoadedPolicy, shared under its threading rule, loaded_policy.hpp).
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/observation_model.hpp"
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
/// Nearest of the 8 headings to `yaw` (radians; ties away from zero).
int nearestHeading(double yaw);

/// Reads a solve's goal (a sampleable region: the sensor needs a goal point)
/// and its first valid start, logging like OMPL's planners. Returns
/// PlannerStatus::UNKNOWN when both are there, else the status to return.
ompl::base::PlannerStatus::StatusType readQuery(const ompl::base::ProblemDefinitionPtr& pdef,
                                                ompl::base::PlannerInputStates& pis,
                                                const std::string& planner,
                                                ompl::base::GoalSampleableRegion** goal,
                                                const ompl::base::State** start);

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
  /// with the resolution of that call, and cached).
  const WorldQuery& worldQuery(const PolicyPlannerConfig& config,
                               const ompl::base::SpaceInformation& si, const std::string& owner);

  /// Forgets the visited cells of the memory patch (a new rollout / run).
  void resetMemory() { observation_.resetEpisode(); }
  /// Marks a cell visited (no-op without a memory patch). step() marks the
  /// pose it senses from; callers mark each pose they move to, so that the
  /// memory stamp of LoopDetector counts it.
  void markVisited(GridCell cell) { observation_.markVisited(cell); }
  /// Cells visited since resetMemory() (0 without a memory patch).
  std::int64_t visitedCellCount() const { return observation_.visitedCellCount(); }

  /// One greedy step from `pose` (whose state is `current`) toward
  /// `goal_point`: the observation model observes on `world` with
  /// si.checkMotion deciding whether a lattice step is free (plus the
  /// motion-validator mask when config.motion_validator_mask or
  /// `force_motion_validator_mask`; the dead-end lookahead unless
  /// `skip_dead_end`), the policy acts greedily, grid::kinematicStep and
  /// si.checkMotion(current, next). Writes the next pose and its state (on
  /// InvalidMotion `next` holds the rejected state; on MaskBlocked it is
  /// unspecified).
  GreedyStep step(const PolicyPlannerConfig& config, const ompl::base::SpaceInformation& si,
                  SpaceKind kind, const WorldQuery& world, const GridPose& pose,
                  const ompl::base::State* current, const Eigen::Vector2d& goal_point, Rng& rng,
                  ompl::base::State* next, GridPose* next_pose, int* action = nullptr,
                  bool skip_dead_end = false, bool force_motion_validator_mask = false);

 private:
  std::shared_ptr<const LoadedPolicy> policy_;
  grid::ObservationModel observation_;
  std::unordered_map<std::uint64_t, bool> step_free_;  // per step() call
  std::shared_ptr<const WorldQuery> fcl_query_;
  std::shared_ptr<const ompl::base::StateValidityChecker> query_checker_;
};

}  // namespace qplan::bridge::detail
