#pragma once
// Unknown obstacles (issue #11 §2): a true world with cells the robot's known
// map lacks, and the mapping layer that learns them from what it senses.
//
// placeNewObstacles() draws the true world from the known map. Candidates are
// either the cells of the known map's optimal grid path (`OnPath`: octileAStar,
// no corner cutting, so every global plan that follows the known optimum is
// wrong there) or any free cell (`Random`); cells within `end_clearance`
// (Chebyshev, cells) of start or goal are never used. Candidates are drawn
// without replacement by a qplan::Rng seeded with `seed`; a drawn cell is kept
// only when the goal stays reachable in the true world (octile, no corner
// cutting) and, with `max_detour_cells` set, the true optimum is at most that
// much longer than the known one. Drawing ends when `count` cells are kept or
// the candidates run out (TrueWorld::added says how many were). Deterministic
// for the same map, task and settings on every platform (qplan::Rng).
//
// Cost. A drawn cell the current true optimal path does not need (neither
// one of its cells nor a side cell of one of its diagonal steps) leaves that
// path optimal and the goal reachable, so it is kept without a search, as a
// search would have decided; any other costs one octile A* of the map. The
// searches of one placement are bounded: at most
// max(1, max_searched_cells / (width x height)). A search takes time in
// proportion to the map's cells (it sets up arrays over the whole grid), so
// the default kPlacementSearchCells bounds the searching at about 2.5 s on a
// 2-core machine whatever the map's size (246 searches on a 450x450 map, 2 on
// a 4096x4096 one). When the bound is reached before `count` cells are kept,
// TrueWorld::search_limit_reached is set and the cells kept so far are
// returned; callers report it as an error naming their option or key.
//
// SensedMap is the robot's belief: the known map plus every true-world cell
// that came within `range_cells` of a sensed position (Chebyshev distance
// between the position and the cell's centre, as a square sensor window of
// the ego patch's shape). The true world only adds obstacles, so the belief
// only gains cells. Frames and units: world-frame map units for positions,
// cells for the range. Not thread safe.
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
  /// The search bound (see "Cost" above): searches x map cells.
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
