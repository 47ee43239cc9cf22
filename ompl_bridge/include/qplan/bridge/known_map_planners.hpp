#pragma once
// Planners for a known map that is wrong: BlindExecution (a global-only
// planner executing its plan blind) and ReplanningGridAStar (grid A* on what
// it sensed, re-planning). Both are OMPL planners on the *true* world's
// SpaceInformation `si`, whose validator checks every executed motion, and
// plan on what the robot knows. What each does and every status:
// docs/ompl-bridge.md, "Unknown obstacles".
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
