#include "planner_query.hpp"

#include <ompl/util/Console.h>

namespace ob = ompl::base;

namespace qplan::bridge::detail {

ob::GoalSampleableRegion* sampleableGoal(const ob::ProblemDefinition& pdef,
                                         const std::string& planner) {
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef.getGoal().get());
  if (goal == nullptr || !goal->canSample()) {
    OMPL_ERROR("%s: the goal must be a sampleable region (e.g. GoalState)", planner.c_str());
    return nullptr;
  }
  return goal;
}

Query readQuery(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                ob::PlannerInputStates& pis, const std::string& planner) {
  Query q;
  q.goal = sampleableGoal(*pdef, planner);
  if (q.goal == nullptr) {
    q.status = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    return q;
  }
  q.start = pis.nextStart();
  if (q.start == nullptr) {
    OMPL_ERROR("%s: no valid start state", planner.c_str());
    q.goal = nullptr;
    q.status = ob::PlannerStatus::INVALID_START;
    return q;
  }
  q.kind = detectSpaceKind(*si->getStateSpace());
  q.start_pose = stateToPose(q.kind, q.start);
  q.goal_state.emplace(si->getStateSpace());
  q.goal->sampleGoal(q.goal_state->get());
  q.goal_pose = stateToPose(q.kind, q.goal_state->get());
  q.goal_tolerance = q.goal->getThreshold();
  return q;
}

}  // namespace qplan::bridge::detail
