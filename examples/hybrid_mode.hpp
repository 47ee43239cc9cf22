#pragma once
// Hybrid mode (issue #4 §4): a global OMPL path (RRTConnect) on the map we
// know, cut into waypoints, and the learned local policy (LocalPolicyStepper)
// driving between them on the *true* world, which has obstacles the global
// map did not have. Header-only so that the example and its test share it.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "qplan/bridge/local_policy_stepper.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan::examples {

struct HybridSettings {
  double waypoint_spacing = 3.0;  ///< arc length between waypoints, cells
  int new_obstacles = 3;          ///< cells added on the global path
  double global_time = 1.0;       ///< RRTConnect time limit, seconds
  /// Step budget per waypoint: spacing * factor (the policy turns in place,
  /// and detours around a new obstacle cost a few extra steps).
  double budget_factor = 6.0;
  int goal_budget = 60;  ///< extra budget for the final waypoint (the goal)
};

struct HybridRun {
  bool global_solved = false;
  bool reached_goal = false;
  int steps = 0;
  double path_length = 0.0;  ///< map units, along the driven states
  int waypoints = 0;         ///< waypoints after cutting (goal included)
  int waypoints_reached = 0;
  int waypoints_skipped = 0;  ///< inside a new obstacle
  GridCell start, goal;
};

namespace detail {

inline Eigen::Vector2d xy(const ompl::base::State* s) {
  const Pose2D p = bridge::stateToPose(bridge::SpaceKind::R2, s);
  return {p.x, p.y};
}

// Points every `spacing` map units of arc length along the path, plus its end.
inline std::vector<Eigen::Vector2d> cutPath(const ompl::geometric::PathGeometric& path,
                                            double spacing) {
  std::vector<Eigen::Vector2d> out;
  double carried = 0.0;  // arc length since the last waypoint
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const Eigen::Vector2d a = xy(path.getState(i - 1)), b = xy(path.getState(i));
    const double len = (b - a).norm();
    double t = spacing - carried;  // distance along this segment of the next cut
    while (t <= len) {
      out.push_back(a + (b - a) * (t / len));
      t += spacing;
    }
    carried = len - (t - spacing);
  }
  const Eigen::Vector2d end = xy(path.getState(path.getStateCount() - 1));
  if (out.empty() || (out.back() - end).norm() > 1e-9) out.push_back(end);
  return out;
}

inline GridCell randomFreeCell(const GridMap& map, Rng& rng) {
  GridCell c;
  do c = {rng.uniformInt(0, map.width() - 1), rng.uniformInt(0, map.height() - 1)};
  while (map.occupied(c));
  return c;
}

}  // namespace detail

/// One seeded hybrid run on `global_map` (what the global planner knows).
/// The true world is global_map plus `settings.new_obstacles` cells placed on
/// the global path, away from start and goal. A fresh stepper is built per
/// run because it is bound to the true world's SpaceInformation.
inline HybridRun runHybrid(const GridMap& global_map, const bridge::PolicyPlannerConfig& config,
                           std::uint64_t seed, const HybridSettings& settings = {}) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  using bridge::SpaceKind;
  Rng rng(seed);
  HybridRun run;

  // Start and goal far enough apart that the path crosses several waypoints.
  const double min_dist = 0.4 * std::max(global_map.width(), global_map.height());
  do {
    run.start = detail::randomFreeCell(global_map, rng);
    run.goal = detail::randomFreeCell(global_map, rng);
  } while (std::hypot(run.start.x - run.goal.x, run.start.y - run.goal.y) < min_dist);

  // (1) Global plan on the known map: point robot, R2.
  auto global_si =
      bridge::makeSpaceInformation(global_map, bridge::RobotShape::point(), SpaceKind::R2);
  og::SimpleSetup ss(global_si);
  ss.setPlanner(std::make_shared<og::RRTConnect>(global_si));
  ob::ScopedState<> s(global_si->getStateSpace()), g(global_si->getStateSpace());
  const Eigen::Vector2d sc = global_map.cellCentre(run.start), gc = global_map.cellCentre(run.goal);
  bridge::poseToState(SpaceKind::R2, {sc.x(), sc.y(), 0.0}, s.get());
  bridge::poseToState(SpaceKind::R2, {gc.x(), gc.y(), 0.0}, g.get());
  ss.setStartAndGoalStates(s, g);
  ss.solve(settings.global_time);
  if (!ss.haveExactSolutionPath()) return run;
  run.global_solved = true;
  ss.simplifySolution();  // shorter, straighter: fewer zig-zag waypoints

  // (2) Interpolate (dense states, so the cut follows the path closely) and
  // cut into waypoints every ~waypoint_spacing cells.
  og::PathGeometric path = ss.getSolutionPath();
  path.interpolate();
  const double res = global_map.resolution();
  const std::vector<Eigen::Vector2d> waypoints =
      detail::cutPath(path, settings.waypoint_spacing * res);
  run.waypoints = static_cast<int>(waypoints.size());

  // (3) The true world: new obstacle cells on the global path, so the plan is
  // wrong there and the local policy has to detour. Not next to start or goal
  // (the goal must stay reachable, and the start free).
  GridMap true_map = global_map;
  const auto nearEnd = [&](GridCell c) {
    return std::max(std::abs(c.x - run.start.x), std::abs(c.y - run.start.y)) <= 1 ||
           std::max(std::abs(c.x - run.goal.x), std::abs(c.y - run.goal.y)) <= 1;
  };
  for (int k = 0, tries = 0; k < settings.new_obstacles && tries < 100; ++tries) {
    const auto i =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(path.getStateCount()) - 1));
    const GridCell c = true_map.cellAt(detail::xy(path.getState(i)));
    if (true_map.occupied(c) || nearEnd(c)) continue;
    true_map.setOccupied(c.x, c.y, true);
    ++k;
  }
  auto si = bridge::makeSpaceInformation(true_map, bridge::RobotShape::point(), SpaceKind::R2);

  // (4) Drive from waypoint to waypoint on the true world.
  bridge::LocalPolicyStepper stepper(si, config);
  ob::ScopedState<> cur(si->getStateSpace()), next(si->getStateSpace());
  bridge::poseToState(SpaceKind::R2, {sc.x(), sc.y(), 0.0}, cur.get());
  const int budget =
      static_cast<int>(std::ceil(settings.waypoint_spacing * settings.budget_factor));
  for (std::size_t w = 0; w < waypoints.size(); ++w) {
    const bool last = w + 1 == waypoints.size();
    // A waypoint inside a new obstacle can never be reached: go for the next.
    if (true_map.occupied(true_map.cellAt(waypoints[w]))) {
      ++run.waypoints_skipped;
      continue;
    }
    // A failed waypoint (blocked, deadlock, budget) is given up, not the run:
    // the next waypoint may be reachable from where the robot stands.
    const int limit = budget + (last ? settings.goal_budget : 0);
    for (int i = 0; i < limit; ++i) {
      const bridge::StepOutcome out = stepper.step(cur.get(), waypoints[w], next.get());
      if (out.status == bridge::StepStatus::Blocked) break;
      const double d = si->distance(cur.get(), next.get());
      if (d > 0.0) ++run.steps;  // "already there" is no step
      run.path_length += d;
      si->copyState(cur.get(), next.get());
      if (out.status == bridge::StepStatus::ReachedSubgoal) {
        ++run.waypoints_reached;
        break;
      }
      if (out.status == bridge::StepStatus::Deadlock) break;
    }
  }
  run.reached_goal = true_map.cellAt(detail::xy(cur.get())) == run.goal;
  return run;
}

}  // namespace qplan::examples
