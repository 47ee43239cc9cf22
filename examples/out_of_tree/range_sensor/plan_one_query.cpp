// plan_one_query: one PolicyPlanner query (qplan::ompl_bridge) with a policy
// trained on the range8 sensor. A 21x21 grid with a short wall, start (2, 3)
// heading east, goal cell (17, 15); prints the status and the path and exits 0
// when the planner returns an exact or approximate solution whose every
// segment is a valid motion.
//
// Usage: plan_one_query CONFIG WEIGHTS
//   CONFIG: the training config (e.g. train.yaml or the run's config.yaml),
//   WEIGHTS: the run's weights.qpw. The range8 plugin must be on
//   QPLAN_PLUGIN_PATH (its build folder) unless it is installed with qplan.
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/types.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// Reached when within half a cell of the goal cell's centre, any heading
/// (SE2's own distance would weigh the yaw too).
class PositionGoal : public ob::GoalState {
 public:
  explicit PositionGoal(const ob::SpaceInformationPtr& si) : ob::GoalState(si) {}
  double distanceGoal(const ob::State* state) const override {
    const qplan::Pose2D a = qplan::bridge::stateToPose(qplan::bridge::SpaceKind::SE2, state);
    const qplan::Pose2D b = qplan::bridge::stateToPose(qplan::bridge::SpaceKind::SE2, getState());
    return std::hypot(a.x - b.x, a.y - b.y);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace qplan;
  using namespace qplan::bridge;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CONFIG WEIGHTS\n", argv[0]);
    return 2;
  }
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    GridMap map(21, 21);
    for (int y = 6; y <= 12; ++y) map.setOccupied(10, y, true);  // a short wall
    auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
    PolicyPlanner planner(si, policyPlannerConfigFromFile(argv[1], argv[2]));

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    const Eigen::Vector2d s = map.cellCentre({2, 3}), g = map.cellCentre({17, 15});
    poseToState(SpaceKind::SE2, {s.x(), s.y(), 0.0}, start.get());
    poseToState(SpaceKind::SE2, {g.x(), g.y(), 0.0}, goal.get());
    pdef->addStartState(start);
    auto goal_region = std::make_shared<PositionGoal>(si);
    goal_region->setState(goal);
    goal_region->setThreshold(0.5);
    pdef->setGoal(goal_region);

    planner.setProblemDefinition(pdef);
    planner.setup();
    const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(10.0));
    std::printf("status: %s; rollout ended: %s\n", status.asString().c_str(),
                toString(planner.lastRolloutEnd()));
    const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION ||
                        status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
    if (!solved || !pdef->hasSolution()) {
      std::printf("no solution path\n");
      return 1;
    }
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    bool valid = path->getStateCount() >= 1;
    for (std::size_t i = 1; i < path->getStateCount(); ++i)
      valid = valid && si->checkMotion(path->getState(i - 1), path->getState(i));
    const Pose2D end = stateToPose(SpaceKind::SE2, path->getStates().back());
    std::printf("path: %zu states, length %.2f, ends at (%.1f, %.1f), %.2f from the goal; %s\n",
                path->getStateCount(), path->length(), end.x, end.y,
                goal_region->distanceGoal(path->getStates().back()),
                valid ? "every segment valid" : "INVALID segment");
    return valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_one_query: %s\n", e.what());
    return 1;
  }
}
