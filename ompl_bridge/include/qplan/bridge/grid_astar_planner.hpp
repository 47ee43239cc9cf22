#pragma once
// GridAStarPlanner: the optimal yardstick of `qplan bench` as an OMPL planner.
// 8-connected A* over a qplan::GridMap with the octile heuristic
// (grid::octileSearch), step costs 1 (axis) and √2 (diagonal) cells; with
// CornerCutting::Forbid a diagonal step needs both orthogonal neighbours free
// (MovingAI's rule). Its path length in cells equals maps::octileShortestPath's
// (the same search without the heuristic, returning only the length) up to
// the last bit of the sum.
//
// What it reads. The grid only: no state validity or motion check goes through
// the SpaceInformation (collision-check counters stay untouched), so the
// answer is exact for the grid model and says nothing about a robot shape the
// grid does not express (which robots it holds for: docs/ompl-bridge.md,
// "GridAStarPlanner").
//
// Start and goal. Every start state of the ProblemDefinition (SE2 or R2, see
// ompl_adapters.hpp) is mapped to the cell containing its (x, y) through the
// map's resolution and origin (GridMap::cellAt); the search starts from all
// of them at cost 0. The goal must be a GoalSampleableRegion (GoalState,
// GoalStates, ...): its samples (up to kMaxGoalSamples) are mapped the same
// way, and the search ends at the nearest goal cell. Start cells that are
// occupied or off the map are dropped; with none left the status is
// INVALID_START, likewise INVALID_GOAL for goals.
//
// The solution. A PathGeometric of the cell centres from the start cell to the
// goal cell (the start and goal states themselves are snapped to their cells'
// centres; a single state when they share a cell). For SE2 each state's yaw is
// the direction of travel of the segment leaving it, the last state keeps the
// last segment's (a single-state path keeps the start state's yaw). Its
// (x, y) length is the octile length times the resolution; for R2 that is
// PathGeometric::length(), for SE2 length() adds OMPL's weighted heading
// changes (SO2 weight 0.5), so compare lastPathLength() there. The path
// is added to the ProblemDefinition and the status is EXACT_SOLUTION when the
// goal region is satisfied by the last state; when it is not (a goal region
// that excludes its cell's centre, or an SE2 GoalState with a small threshold
// whose yaw is not the last segment's: use a position-only goal there) the
// path is added as approximate with its distance to the goal and the status
// is APPROXIMATE_SOLUTION.
//
// Failures. The termination condition is checked every kTerminationCheckPeriod
// expansions: TIMEOUT, no path added. An exhausted search (no 8-connected
// grid path exists under the rule) is ABORT, no path added, with
// provingSolutionNonExistence false (why: docs/ompl-bridge.md). Goals that are
// not sampleable regions give UNRECOGNIZED_GOAL_TYPE.
//
// Expansions. The number of distinct cells expanded by the last solve (A*
// never reopens a cell) is expansions(), and the planner progress property
// "expansions INTEGER", which ompl::tools::Benchmark records both as progress
// data and, through Planner::getPlannerData, as a run property.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <ompl/base/Planner.h>

#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge {

/// An 8-connected octile shortest path on `map`: the cells from `start` to
/// `goal` (both included; one cell when equal) and its length in cells.
struct OctileGridPath {
  std::vector<GridCell> cells;
  double length = 0.0;
  std::uint64_t expansions = 0;
};

/// A* from `start` to `goal` (octile heuristic): the path, or nullopt when
/// either end is occupied / off the map or the goal is unreachable. The same
/// metric and corner rule as maps::octileShortestPath.
std::optional<OctileGridPath> octileAStar(const GridMap& map, GridCell start, GridCell goal,
                                          CornerCutting rule = CornerCutting::Forbid);

class GridAStarPlanner : public ompl::base::Planner {
 public:
  /// Goal samples used at most (GoalStates with more states use the first ones).
  static constexpr unsigned int kMaxGoalSamples = 64;
  /// Expansions between two checks of the termination condition.
  static constexpr std::uint64_t kTerminationCheckPeriod = 256;

  /// Throws std::invalid_argument for a null map (or si) or a state space
  /// other than SE2 / RealVector(2).
  GridAStarPlanner(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const GridMap> map,
                   CornerCutting rule);

  using ompl::base::Planner::solve;  // solve(double seconds) etc.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;

  const GridMap& map() const { return *map_; }
  CornerCutting cornerCutting() const { return rule_; }
  /// Cells expanded by the last solve (0 after clear()).
  std::uint64_t expansions() const { return expansions_.load(std::memory_order_relaxed); }
  /// The cells of the last solution path (empty when the last solve found none).
  const std::vector<GridCell>& lastPathCells() const { return last_cells_; }
  /// Its length in map units (cells × resolution); 0 when there is none.
  double lastPathLength() const { return last_length_; }

 private:
  std::shared_ptr<const GridMap> map_;
  CornerCutting rule_;
  std::atomic<std::uint64_t> expansions_{0};
  std::vector<GridCell> last_cells_;
  double last_length_ = 0.0;
};

}  // namespace qplan::bridge
