#pragma once
// The motion-model optimum: Dijkstra over (x, y, heading) with the three
// actions, step cost = Euclidean step length. Every evaluation's yardstick.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

struct OptimalPath {
  double length = 0.0;       // Euclidean
  std::vector<int> actions;  // one optimal action sequence
};

/// Shortest path from `start` to any heading on `goal`, or nullopt when the
/// goal cannot be reached under the motion model.
std::optional<OptimalPath> motionModelOptimum(const GridMap& map, const GridPose& start,
                                              GridCell goal, CornerCutting rule);

/// Only the length; cheaper (no path reconstruction).
std::optional<double> motionModelOptimalLength(const GridMap& map, const GridPose& start,
                                               GridCell goal, CornerCutting rule);

/// Fewest actions from `start` to `goal` (the paper counts path length in
/// steps), or nullopt when unreachable.
std::optional<int> motionModelMinSteps(const GridMap& map, const GridPose& start, GridCell goal,
                                       CornerCutting rule);

/// Calls visit(nx, ny, cost) for each 8-connected step out of cell (x, y)
/// that may be taken: into a free in-bounds cell, and for a diagonal under
/// CornerCutting::Forbid only when both side cells are free (MovingAI's rule).
/// cost is 1 (axis) or sqrt(2) (diagonal) cells. The step rule of every
/// octile search (maps::octileShortestPath, bridge::octileAStar).
template <class Visit>
void forEachOctileStep(const GridMap& map, int x, int y, CornerCutting rule, Visit&& visit) {
  static const double kDiagonal = std::sqrt(2.0);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const int nx = x + dx, ny = y + dy;
      if (map.occupied(nx, ny)) continue;
      const bool diagonal = dx != 0 && dy != 0;
      if (diagonal && rule == CornerCutting::Forbid &&
          (map.occupied(x + dx, y) || map.occupied(x, y + dy)))
        continue;
      visit(nx, ny, diagonal ? kDiagonal : 1.0);
    }
}

/// Euclidean cost-to-go to `goal` from every pose, indexed
/// (y * width + x) * kHeadings + heading; infinity where the goal cannot be
/// reached. One reverse Dijkstra: the optimal actions of every pose at once.
std::vector<double> costToGoal(const GridMap& map, GridCell goal, CornerCutting rule);

/// Breadth-first reachability under the motion model, with buffers reused
/// across calls (task generators test thousands of candidate tasks).
class ReachabilityChecker {
 public:
  bool reachable(const GridMap& map, const GridPose& start, GridCell goal, CornerCutting rule);

 private:
  std::vector<std::uint32_t> visited_stamp_;
  std::vector<int> frontier_;
  std::uint32_t stamp_ = 0;
};

}  // namespace qplan::grid
