#include "qplan/bridge/local_policy_stepper.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "qplan/bridge/policy_step_core.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"

namespace ob = ompl::base;

namespace qplan::bridge {

namespace {
constexpr const char* kOwner = "LocalPolicyStepper";

void checkResolution(const PolicyPlannerConfig& config) {
  if (!(config.resolution > 0.0) || !std::isfinite(config.resolution))
    throw ConfigError(std::string(kOwner) +
                      ": resolution (the grid cell size): expected a finite value > 0, got " +
                      std::to_string(config.resolution));
}
}  // namespace

const char* toString(StepStatus status) {
  switch (status) {
    case StepStatus::Advanced:
      return "advanced";
    case StepStatus::ReachedSubgoal:
      return "reached_subgoal";
    case StepStatus::Blocked:
      return "blocked";
    case StepStatus::Deadlock:
      return "deadlock";
    case StepStatus::Rotated:
      return "rotated";
  }
  return "?";
}

LocalPolicyStepper::LocalPolicyStepper(ob::SpaceInformationPtr si, PolicyPlannerConfig config)
    : si_(std::move(si)),
      config_(std::move(config)),
      kind_(detectSpaceKind(*si_->getStateSpace())),
      core_(std::make_unique<detail::PolicyStepCore>()),
      rng_(config_.seed) {
  checkResolution(config_);
  core_->load(config_, kOwner);
}

LocalPolicyStepper::LocalPolicyStepper(ob::SpaceInformationPtr si,
                                       std::shared_ptr<const LoadedPolicy> policy,
                                       PolicyPlannerConfig config)
    : si_(std::move(si)),
      config_(std::move(config)),
      kind_(detectSpaceKind(*si_->getStateSpace())),
      core_(std::make_unique<detail::PolicyStepCore>()),
      rng_(config_.seed) {
  checkResolution(config_);
  if (!policy) throw std::invalid_argument("LocalPolicyStepper: null LoadedPolicy");
  policy->describeIn(config_);
  core_->use(std::move(policy));
}

void LocalPolicyStepper::setTurnInPlace(bool on) {
  turn_in_place_ = on;
  spin_direction_ = 0;
}

LocalPolicyStepper::~LocalPolicyStepper() = default;

const grid::ObservationModel& LocalPolicyStepper::observationModel() const {
  return core_->observationModel();
}

void LocalPolicyStepper::reset() {
  seen_.clear();
  core_->beginQuery();
  core_->resetMemory();
  seen_subgoal_.reset();
  last_pose_.reset();
  spin_direction_ = 0;
}

GridCell LocalPolicyStepper::cellOf(const Eigen::Vector2d& point) const {
  return detail::cellOf(config_, point.x(), point.y());
}

StepOutcome LocalPolicyStepper::step(const ob::State* current, const Eigen::Vector2d& subgoal,
                                     ob::State* next) {
  const WorldQuery& world = core_->worldQuery(config_, *si_, kOwner);
  const GridCell goal_cell = cellOf(subgoal);
  if (seen_subgoal_ != goal_cell) {
    seen_.clear();
    seen_subgoal_ = goal_cell;
    spin_direction_ = 0;
  }
  const Eigen::Vector2d goal_point = detail::cellCentre(config_, goal_cell);

  const Pose2D here = stateToPose(kind_, current);
  const GridCell cell = detail::cellOf(config_, here.x, here.y);
  GridPose pose{cell.x, cell.y, 0};
  if (kind_ == SpaceKind::SE2)
    pose.heading = grid::nearestHeading(here.yaw);
  else if (last_pose_ && last_pose_->cell() == cell)
    pose.heading = last_pose_->heading;
  else
    pose.heading = cell == goal_cell ? 0 : grid::headingToward(cell, goal_cell);

  StepOutcome out;
  out.pose = pose;
  if (cell == goal_cell) {
    si_->copyState(next, current);
    last_pose_ = pose;
    out.status = StepStatus::ReachedSubgoal;
    return out;
  }

  // Snap onto the grid first (a step of its own, as PolicyPlanner's start).
  poseToState(kind_, detail::worldPose(config_, pose), next);
  if (si_->distance(current, next) > 1e-9) {
    if (!si_->checkMotion(current, next)) {
      si_->copyState(next, current);
      out.status = StepStatus::Blocked;
      return out;
    }
    last_pose_ = pose;
    out.status = StepStatus::Advanced;
    return out;
  }

  core_->markVisited(pose.cell());
  seen_.repeats(pose, core_->visitedCellCount());
  // Rotation shim: face the sub-goal before the policy drives (the policy
  // cannot turn sharper than 45° per cell, which a 1-cell door needs).
  // Not during a blocked-spin recovery, which turns the other way at times.
  if (turn_in_place_ && spin_direction_ == 0) {
    const int diff = grid::wrapHeading(grid::headingToward(cell, goal_cell) - pose.heading);
    if (diff >= 2 && diff <= 6) {
      const GridPose spun{pose.x, pose.y, grid::wrapHeading(pose.heading + (diff <= 4 ? 1 : -1))};
      poseToState(kind_, detail::worldPose(config_, spun), next);
      if (kind_ == SpaceKind::R2 ||
          core_->checkMotion(config_, *si_, kind_, pose, current, spun, next)) {
        out.pose = spun;
        last_pose_ = spun;
        out.status = seen_.repeats(spun, core_->visitedCellCount()) ? StepStatus::Deadlock
                                                                    : StepStatus::Rotated;
        return out;
      }
    }
  }
  GridPose next_pose;
  const detail::GreedyStep result =
      core_->step(config_, *si_, kind_, world, pose, current, goal_point, rng_, next, &next_pose,
                  &out.action, /*skip_dead_end=*/turn_in_place_,
                  /*force_motion_validator_mask=*/turn_in_place_);
  if (result != detail::GreedyStep::Ok) {
    if (turn_in_place_) {
      if (spin_direction_ == 0) {
        // Toward the sub-goal: the shorter way round (left on a tie).
        const int diff = grid::wrapHeading(grid::headingToward(cell, goal_cell) - pose.heading);
        spin_direction_ = diff >= 1 && diff <= 4 ? 1 : -1;
        if (diff == 0) spin_direction_ = 1;
      }
      const GridPose spun{pose.x, pose.y, grid::wrapHeading(pose.heading + spin_direction_)};
      poseToState(kind_, detail::worldPose(config_, spun), next);
      if (kind_ == SpaceKind::R2 ||
          core_->checkMotion(config_, *si_, kind_, pose, current, spun, next)) {
        out.action = -1;
        out.pose = spun;
        last_pose_ = spun;
        out.status = seen_.repeats(spun, core_->visitedCellCount()) ? StepStatus::Deadlock
                                                                    : StepStatus::Rotated;
        return out;
      }
    }
    si_->copyState(next, current);
    last_pose_ = pose;
    out.status = StepStatus::Blocked;
    return out;
  }
  spin_direction_ = 0;
  out.pose = next_pose;
  last_pose_ = next_pose;
  core_->markVisited(next_pose.cell());
  if (grid::isSpin(out.action))  // weights trained with actions: paper3_plus_spin
    out.status = seen_.repeats(next_pose, core_->visitedCellCount()) ? StepStatus::Deadlock
                                                                     : StepStatus::Rotated;
  else if (next_pose.cell() == goal_cell)
    out.status = StepStatus::ReachedSubgoal;
  else if (seen_.repeats(next_pose, core_->visitedCellCount()))
    out.status = StepStatus::Deadlock;
  else
    out.status = StepStatus::Advanced;
  return out;
}

}  // namespace qplan::bridge
