#pragma once
// Internal: the query a qplan planner's solve() reads first from its
// ProblemDefinition (PolicyPlanner, HybridPlanner, BlindExecution and
// ReplanningGridAStar; GridAStarPlanner, which reads every start and many
// goal samples, shares the goal check). Errors are logged as OMPL's planners
// log them and returned as the status solve() returns.
#include <optional>
#include <string>

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge::detail {

/// One solve's start and goal.
struct Query {
  /// PlannerStatus::UNKNOWN when the query was read; otherwise the status
  /// solve() returns (UNRECOGNIZED_GOAL_TYPE, INVALID_START) and the fields
  /// below are unset.
  ompl::base::PlannerStatus::StatusType status = ompl::base::PlannerStatus::UNKNOWN;
  /// The goal region (the ProblemDefinition's).
  ompl::base::GoalSampleableRegion* goal = nullptr;
  /// The first valid start state (PlannerInputStates::nextStart).
  const ompl::base::State* start = nullptr;
  SpaceKind kind = SpaceKind::SE2;
  Pose2D start_pose;
  /// One sample of the goal region, taken once per solve, and its pose.
  std::optional<ompl::base::ScopedState<>> goal_state;
  Pose2D goal_pose;
  /// The goal region's threshold (Goal::getThreshold), map units.
  double goal_tolerance = 0.0;

  explicit operator bool() const { return status == ompl::base::PlannerStatus::UNKNOWN; }
};

/// The goal of `pdef` as a sampleable region (a policy's sensor and the grid
/// planners need a goal point), or null after logging "<planner>: the goal
/// must be a sampleable region (e.g. GoalState)".
ompl::base::GoalSampleableRegion* sampleableGoal(const ompl::base::ProblemDefinition& pdef,
                                                 const std::string& planner);

/// Reads the goal (sampleableGoal: else UNRECOGNIZED_GOAL_TYPE), then the
/// first valid start (else "<planner>: no valid start state", INVALID_START),
/// then the space kind of `si` and one goal sample.
Query readQuery(const ompl::base::SpaceInformationPtr& si,
                const ompl::base::ProblemDefinitionPtr& pdef, ompl::base::PlannerInputStates& pis,
                const std::string& planner);

}  // namespace qplan::bridge::detail
