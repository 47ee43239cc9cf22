#pragma once
// The motion-model optimum: the shortest path over (x, y, heading) with the
// three actions (or, where an ActionSet is taken, with that set's actions: a
// spin costs length 0 and one step), step cost = Euclidean step length. Every evaluation's
// yardstick. The searches are A* toward the goal (octile or Chebyshev
// heuristic) and stop once the goal's cost is settled, so their work grows
// with the part of the map between start and goal, not with the map.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

struct OptimalPath {
  double length = 0.0;       // Euclidean
  std::vector<int> actions;  // one optimal action sequence
};

/// Shortest path from `start` to any heading on `goal`, or nullopt when the
/// goal cannot be reached under the motion model (the three actions only).
/// The free functions use a temporary MotionModelSearch.
std::optional<OptimalPath> motionModelOptimum(const GridMap& map, const GridPose& start,
                                              GridCell goal, CornerCutting rule);

/// Only the length; cheaper (no path reconstruction).
std::optional<double> motionModelOptimalLength(const GridMap& map, const GridPose& start,
                                               GridCell goal, CornerCutting rule,
                                               ActionSet actions = ActionSet::Paper3);

/// Fewest actions from `start` to `goal` (the paper counts path length in
/// steps), or nullopt when unreachable.
std::optional<int> motionModelMinSteps(const GridMap& map, const GridPose& start, GridCell goal,
                                       CornerCutting rule, ActionSet actions = ActionSet::Paper3);

/// Euclidean cost-to-go to `goal` from every pose, indexed
/// (y * width + x) * kHeadings + heading; infinity where the goal cannot be
/// reached. One reverse Dijkstra: the optimal actions of every pose at once.
/// The three actions only.
std::vector<double> costToGoal(const GridMap& map, GridCell goal, CornerCutting rule);

/// The motion-model searches with their buffers, reused across calls (task
/// generators test thousands of candidate tasks, grid_env computes the
/// optimum of every evaluated episode). Not thread-safe; one per thread.
///
/// Results are exactly those of a full Dijkstra: the length is the smallest
/// left-to-right floating-point sum of step lengths over all paths, which
/// does not depend on the search order. Memory: one bit per pose (0.125 bytes
/// per (x, y, heading), 1 byte per cell) for reachable(); optimalLength(),
/// optimum() and minSteps() store a cost per pose only in the 8x8-cell tiles
/// the search touches (64 bytes per touched cell), plus the open list.
class MotionModelSearch {
 public:
  /// Whether `goal` can be reached from `start` (greedy best-first search).
  bool reachable(const GridMap& map, const GridPose& start, GridCell goal, CornerCutting rule,
                 ActionSet actions = ActionSet::Paper3);
  std::optional<double> optimalLength(const GridMap& map, const GridPose& start, GridCell goal,
                                      CornerCutting rule, ActionSet actions = ActionSet::Paper3);
  /// The three actions only.
  std::optional<OptimalPath> optimum(const GridMap& map, const GridPose& start, GridCell goal,
                                     CornerCutting rule);
  std::optional<int> minSteps(const GridMap& map, const GridPose& start, GridCell goal,
                              CornerCutting rule, ActionSet actions = ActionSet::Paper3);
  /// Cells whose costs the last optimalLength/optimum/minSteps stored (tiles
  /// touched x 64); for tests and benchmarks of the search's reach.
  std::size_t touchedCells() const { return touched_.size() * kTileCells; }

 private:
  static constexpr int kTileShift = 3;  // 8x8-cell tiles
  static constexpr std::size_t kTileCells = std::size_t{1} << (2 * kTileShift);
  struct Entry {
    double f, g;
    std::uint64_t state;
  };
  enum class Cost { Length, Steps };
  /// A* from start; returns the goal pose reached at the smallest cost.
  std::optional<GridPose> search(const GridMap& map, const GridPose& start, GridCell goal,
                                 CornerCutting rule, Cost cost, ActionSet actions);
  void beginTiles(const GridMap& map);
  double& cost(int x, int y, int heading);             // allocates the tile
  double storedCost(int x, int y, int heading) const;  // infinity outside stored tiles

  int width_ = 0, tiles_x_ = 0;
  std::vector<std::int32_t> tile_of_;            // tile position -> slot in pool_, -1 = none
  std::vector<std::size_t> touched_;             // tile positions in use this search
  std::vector<std::unique_ptr<double[]>> pool_;  // kTileCells * 8 costs per slot
  std::vector<Entry> open_;
  std::vector<std::uint64_t> seen_;  // reachable(): one bit per pose
};

/// Kept for callers of the former BFS checker.
using ReachabilityChecker = MotionModelSearch;

}  // namespace qplan::grid
