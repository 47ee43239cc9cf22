#pragma once
// Unknown obstacles: a true world with cells the robot's known map lacks
// (placeNewObstacles), and the mapping layer that learns them from what it
// senses (SensedMap). How cells are drawn, what a placement costs and its
// bound: docs/ompl-bridge.md, "Unknown obstacles".
//
// placeNewObstacles is deterministic for the same map, task and settings on
// every platform (qplan::Rng). The true world only adds obstacles, so a
// SensedMap's belief only gains cells.
//
// Frames and units: world-frame map units for positions, cells for ranges and
// clearances (Chebyshev). Not thread safe.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge {

/// The most cells one placement adds (`qplan plan --new-obstacles`, a bench
/// task set's `new_obstacles.count`).
constexpr int kMaxNewObstacles = 10000;
/// The default bound of one placement's work: searches x map cells.
constexpr std::uint64_t kPlacementSearchCells = 50'000'000;

struct NewObstacleSettings {
  enum class Placement { OnPath, Random };
  int count = 5;                                 ///< cells to add, 0..kMaxNewObstacles
  Placement placement = Placement::OnPath;       ///< where candidates come from
  std::optional<double> max_detour_cells = 4.0;  ///< nullopt: any detour, goal reachable
  std::uint64_t seed = 0;                        ///< the candidate draw
  int end_clearance = 1;                         ///< cells around start and goal kept free
  /// The search bound: searches x map cells (docs/ompl-bridge.md, "Unknown
  /// obstacles").
  std::uint64_t max_searched_cells = kPlacementSearchCells;
};

struct TrueWorld {
  GridMap map;                  ///< the known map plus `added`
  std::vector<GridCell> added;  ///< in the order they were kept
  double optimal_cells = 0.0;   ///< the true world's octile optimum, cells
  int searches = 0;             ///< A* searches made for the cells drawn on the optimum
  int max_searches = 0;         ///< the bound on `searches` for this map
  /// The bound was reached with fewer than `count` cells kept and candidates left.
  bool search_limit_reached = false;
};

/// The true world for the task `start` → `goal` on `known`. Throws
/// std::invalid_argument when the goal is unreachable on the known map itself
/// or `count` is outside 0..kMaxNewObstacles.
TrueWorld placeNewObstacles(const GridMap& known, GridCell start, GridCell goal,
                            const NewObstacleSettings& settings);

class SensedMap {
 public:
  /// `truth` must have `known`'s size, resolution and origin (throws
  /// std::invalid_argument otherwise); range_cells >= 0.
  SensedMap(const GridMap& known, std::shared_ptr<const GridMap> truth, double range_cells);

  /// Senses from world-frame position `p`: every true obstacle within range
  /// joins the belief. Returns how many cells were new to it.
  int sense(const Eigen::Vector2d& p);
  /// The known map plus what was sensed.
  const GridMap& belief() const { return belief_; }
  double rangeCells() const { return range_cells_; }

 private:
  GridMap belief_;
  std::shared_ptr<const GridMap> truth_;
  double range_cells_;
};

}  // namespace qplan::bridge
