#pragma once
// GridAStarPlanner: the optimal yardstick of `qplan bench` as an OMPL planner,
// 8-connected A* over a qplan::GridMap (grid::octileSearch, octile heuristic).
// Start and goal mapping, the solution path, every status and the expansions
// property: docs/ompl-bridge.md, "GridAStarPlanner".
//
// It reads the grid only: no state validity or motion check goes through the
// SpaceInformation (its collision-check counters stay untouched), so the
// answer is exact for the grid model and says nothing about a robot shape the
// grid does not express.
//
// Statuses: EXACT_SOLUTION, or APPROXIMATE_SOLUTION when the last cell centre
// misses the goal region; INVALID_START / INVALID_GOAL when every start / goal
// cell is occupied or off the map; UNRECOGNIZED_GOAL_TYPE for a goal that is
// not a GoalSampleableRegion; TIMEOUT and ABORT (no grid path;
// provingSolutionNonExistence false) add no path.
//
// Units and frames: states in the SpaceInformation's space (SE2 or R2), world
// frame, map units; lastPathLength() in map units. Not thread safe.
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
