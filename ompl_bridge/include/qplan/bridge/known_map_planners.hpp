#pragma once
// Planners for a known map that is wrong (issue #11 §2). Both are OMPL
// planners on the *true* world's SpaceInformation `si` (the world the robot
// moves in, whose validator checks every executed motion) and plan on what the
// robot knows.
//
// BlindExecution: a global-only planner executing its plan blind. The inner
// planner plans on `known_si` (the known map, same kind of space, bounds and
// frame as `si`); its solution is then driven in the true world state by
// state, and the first motion that is invalid there ends the run: the path up
// to the last valid state is added as approximate and the status is
// APPROXIMATE_SOLUTION. A plan that is valid in the true world is added as
// the inner planner gave it, with the inner status. Failures of the inner
// planner are returned as they are, with no path.
//
// ReplanningGridAStar: the classical baseline a user would pick. Grid A*
// (octileAStar, no corner cutting) on the belief (SensedMap: the known map
// plus what was sensed), executed cell by cell in the true world; after each
// move it senses within `sensor_range_cells` of the robot's position and
// re-plans from its cell when a newly sensed cell lies on the rest of its
// path. The start is sensed before the first plan. Success: the goal cell is
// reached (EXACT_SOLUTION); a belief with no path to the goal (ABORT, with the
// driven path as approximate when the robot moved), a true-world motion that
// is invalid (APPROXIMATE_SOLUTION: a sensor range below one cell lets that
// happen), or the termination condition (TIMEOUT) end it.
//
// Start and goal as for GridAStarPlanner: the first start state's cell, and
// the cell of the goal's first sample (a GoalSampleableRegion). Units and
// frames: world-frame map units; ranges in cells. Not thread safe.
#include <memory>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include "qplan/bridge/execution_stats.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::bridge {

class BlindExecution : public ompl::base::Planner, public ReportsExecution {
 public:
  /// `inner` must be built on `known_si`; throws std::invalid_argument on a
  /// null planner or spaces of different kinds.
  BlindExecution(const ompl::base::SpaceInformationPtr& si,
                 ompl::base::SpaceInformationPtr known_si, ompl::base::PlannerPtr inner);
  using ompl::base::Planner::solve;  // solve(double seconds) etc.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void setup() override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;
  ExecutionStats executionStats() const override { return stats_; }

 private:
  ompl::base::SpaceInformationPtr known_si_;
  ompl::base::PlannerPtr inner_;
  ExecutionStats stats_;
};

class ReplanningGridAStar : public ompl::base::Planner, public ReportsExecution {
 public:
  /// `known` and `truth` share one grid (size, resolution, origin) and `si`
  /// is built on `truth`; sensor_range_cells >= 0. Throws
  /// std::invalid_argument otherwise.
  ReplanningGridAStar(const ompl::base::SpaceInformationPtr& si,
                      std::shared_ptr<const GridMap> known, std::shared_ptr<const GridMap> truth,
                      double sensor_range_cells);
  using ompl::base::Planner::solve;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  ExecutionStats executionStats() const override { return stats_; }

 private:
  std::shared_ptr<const GridMap> known_, truth_;
  double range_;
  ExecutionStats stats_;
};

}  // namespace qplan::bridge
