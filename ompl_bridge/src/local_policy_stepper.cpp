#include "qplan/bridge/local_policy_stepper.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "qplan/bridge/policy_step_core.hpp"
#include "qplan/grid/motion.hpp"

namespace ob = ompl::base;

namespace qplan::bridge {

namespace {

constexpr const char* kOwner = "LocalPolicyStepper";

std::uint64_t poseKey(const GridPose& p) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.x)) << 32) ^
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.y)) << 3) ^
         static_cast<std::uint64_t>(p.heading & 7);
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
  }
  return "?";
}

LocalPolicyStepper::LocalPolicyStepper(ob::SpaceInformationPtr si, PolicyPlannerConfig config)
    : si_(std::move(si)),
      config_(std::move(config)),
      kind_(detectSpaceKind(*si_->getStateSpace())),
      core_(std::make_unique<detail::PolicyStepCore>()),
      rng_(config_.seed) {
  if (!(config_.resolution > 0.0) || !std::isfinite(config_.resolution))
    throw std::invalid_argument("LocalPolicyStepper: the grid resolution must be > 0");
  core_->load(config_, kOwner);
}

LocalPolicyStepper::~LocalPolicyStepper() = default;

void LocalPolicyStepper::reset() {
  seen_.clear();
  seen_subgoal_.reset();
  last_pose_.reset();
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
  }
  const Eigen::Vector2d goal_point = detail::cellCentre(config_, goal_cell);

  const Pose2D here = stateToPose(kind_, current);
  const GridCell cell = detail::cellOf(config_, here.x, here.y);
  GridPose pose{cell.x, cell.y, 0};
  if (kind_ == SpaceKind::SE2)
    pose.heading = detail::nearestHeading(here.yaw);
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

  seen_.insert(poseKey(pose));
  GridPose next_pose;
  const detail::GreedyStep result = core_->step(config_, *si_, kind_, world, pose, current,
                                                goal_point, rng_, next, &next_pose, &out.action);
  if (result != detail::GreedyStep::Ok) {
    si_->copyState(next, current);
    last_pose_ = pose;
    out.status = StepStatus::Blocked;
    return out;
  }
  out.pose = next_pose;
  last_pose_ = next_pose;
  if (next_pose.cell() == goal_cell)
    out.status = StepStatus::ReachedSubgoal;
  else if (!seen_.insert(poseKey(next_pose)).second)
    out.status = StepStatus::Deadlock;
  else
    out.status = StepStatus::Advanced;
  return out;
}

}  // namespace qplan::bridge
