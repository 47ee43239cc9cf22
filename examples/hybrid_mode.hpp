#pragma once
// Hybrid mode (docs/ompl-bridge.md, "HybridPlanner"): bridge::HybridPlanner plans globally with
// RRTConnect on the map the robot knows and lets the learned local policy
// drive between waypoints on the *true* world, which has obstacles the known
// map did not have. Header-only so that the example and its test share it.
//
// The new obstacles are cells of the known map's optimal grid path (8-connected,
// no corner cutting), away from start and goal, that leave a local detour: the
// global planner's paths run close to that path, so the plan is wrong there.
// Each run reports whether its first global path actually crosses one.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"

namespace qplan::examples {

/// The local policy the example uses: the curriculum's dense-stage Double BP Q
/// policy of the qplan config set (ego_patch, memory patch, dead-end mask).
inline bridge::PolicyPlannerConfig defaultLocalPolicy(double resolution = 1.0) {
  const std::string stage =
      std::string(QPLAN_SOURCE_DIR) + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  return bridge::policyPlannerConfigFromFile(stage + "config.yaml", stage + "weights.qpw",
                                             resolution);
}

struct HybridTask {
  GridCell start, goal;
};

struct HybridRunSettings {
  int new_obstacles = 3;          ///< cells added on the optimal path of the known map
  double max_detour_cells = 4.0;  ///< how much longer they may make the optimum
  /// Re-plans know the new cells within this range of the driven path.
  double sensor_range_cells = 3.0;
  /// The robot: a circle of 0.25 cells moves like the grid's forbid rule
  /// (MovingAI's optimal lengths assume it).
  double robot_radius_cells = 0.25;
  bridge::HybridSettings planner;
};

struct HybridRun {
  bool reached_goal = false;
  bool plan_invalidated = false;  ///< the first global path crosses a new obstacle
  int new_obstacles = 0;          ///< cells actually added
  double path_length = 0.0;       ///< map units, along the driven states
  bridge::HybridPlanner::Report report;
};

/// One hybrid run on `known_map` from task.start to task.goal. `seed` places
/// the new obstacles; OMPL's global RNG (ompl::RNG::setSeed) drives RRTConnect.
inline HybridRun runHybrid(const GridMap& known_map, const bridge::PolicyPlannerConfig& local,
                           const HybridTask& task, std::uint64_t seed,
                           const HybridRunSettings& settings = {}) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  using bridge::SpaceKind;
  HybridRun run;
  const double res = known_map.resolution();
  const auto robot = settings.robot_radius_cells > 0.0
                         ? bridge::RobotShape::circle(settings.robot_radius_cells * res)
                         : bridge::RobotShape::point();

  // The true world: new cells on the optimal path, not next to start or goal,
  // that leave a local detour: the true world's optimum stays within
  // `max_detour_cells` of the known one. Closing a 1-cell door would make the
  // task one for a new global plan with the obstacle mapped, not for the
  // local policy.
  bridge::NewObstacleSettings placement;
  placement.count = settings.new_obstacles;
  placement.placement = bridge::NewObstacleSettings::Placement::OnPath;
  placement.max_detour_cells = settings.max_detour_cells;
  placement.seed = seed;
  bridge::TrueWorld world = bridge::placeNewObstacles(known_map, task.start, task.goal, placement);
  run.new_obstacles = static_cast<int>(world.added.size());
  auto true_map = std::make_shared<const GridMap>(std::move(world.map));

  auto known_si = bridge::makeSpaceInformation(known_map, robot, SpaceKind::R2);
  auto true_si = bridge::makeSpaceInformation(*true_map, robot, SpaceKind::R2);
  bridge::HybridPlanner planner(true_si, local, known_si, settings.planner);
  bool first_plan = true;
  planner.setGlobalPathCallback([&](const og::PathGeometric& global_path) {
    if (!first_plan) return;
    first_plan = false;
    for (std::size_t i = 1; i < global_path.getStateCount(); ++i)
      if (!true_si->checkMotion(global_path.getState(i - 1), global_path.getState(i)))
        run.plan_invalidated = true;
  });
  // The mapping layer: a re-plan knows the new cells the robot has passed
  // within its sensor's range (the ego patch's 3 cells).
  planner.setReplanWorld([&](const og::PathGeometric& driven) {
    bridge::SensedMap sensed(known_map, true_map, settings.sensor_range_cells);
    for (std::size_t i = 0; i < driven.getStateCount(); ++i) {
      const Pose2D p = bridge::stateToPose(SpaceKind::R2, driven.getState(i));
      sensed.sense({p.x, p.y});
    }
    auto belief = std::make_shared<const GridMap>(sensed.belief());
    return bridge::PlanningWorld{bridge::makeSpaceInformation(*belief, robot, SpaceKind::R2),
                                 belief};
  });
  planner.setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(true_si);
  ob::ScopedState<> s(true_si->getStateSpace()), g(true_si->getStateSpace());
  const Eigen::Vector2d sc = known_map.cellCentre(task.start), gc = known_map.cellCentre(task.goal);
  bridge::poseToState(SpaceKind::R2, {sc.x(), sc.y(), 0.0}, s.get());
  bridge::poseToState(SpaceKind::R2, {gc.x(), gc.y(), 0.0}, g.get());
  pdef->setStartAndGoalStates(s, g, bridge::kGoalToleranceCells * res);  // the goal cell
  planner.setProblemDefinition(pdef);
  const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(30.0));
  run.reached_goal = status == ob::PlannerStatus::EXACT_SOLUTION;
  run.report = planner.lastReport();
  if (pdef->hasSolution())
    run.path_length = pdef->getSolutionPath()->as<og::PathGeometric>()->length();
  return run;
}

}  // namespace qplan::examples
