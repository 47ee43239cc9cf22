#pragma once
// The octile search: shortest paths over the cells of a GridMap, 8-connected,
// step costs 1 (axis) and sqrt(2) (diagonal) cells; under CornerCutting::Forbid
// a diagonal step needs both side cells free (MovingAI's rule). The one search
// behind maps::octileShortestPath (MovingAI's optimal lengths, the bench's
// yardstick) and the OMPL bridge's GridAStarPlanner and octileAStar.
//
// Deterministic: the open list orders entries by f, then the deeper entry
// (larger g), then the lower cell index; a cell is expanded at most once (with
// a consistent heuristic the first expansion is optimal). Lengths are sums of
// 1 and sqrt(2) in the order the search adds them, so A* and Dijkstra may
// differ in the last bit on the same query; each caller keeps its choice.
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

struct OctileSearchOptions {
  /// A* with the octile distance to the nearest goal (admissible and
  /// consistent); false: no heuristic, so cells are expanded in order of
  /// distance (Dijkstra).
  bool heuristic = true;
  /// Reconstruct the path (OctileSearchResult::cells); false saves a parent
  /// index per cell when only the length is wanted.
  bool path = true;
  /// Polled every stop_check_period expansions (not at 0); true ends the
  /// search as Stopped. Empty: never stops early.
  std::function<bool()> stop;
  std::uint64_t stop_check_period = 256;
  /// When set, receives the expansion count after every expansion (relaxed
  /// stores: another thread may read it while the search runs).
  std::atomic<std::uint64_t>* expansions = nullptr;
};

enum class OctileSearchEnd { Found, Exhausted, Stopped };

struct OctileSearchResult {
  OctileSearchEnd end = OctileSearchEnd::Exhausted;
  std::vector<GridCell> cells;   ///< Found with options.path: start cell first, goal cell last
  double length = 0.0;           ///< Found: the path's length in cells
  std::uint64_t expansions = 0;  ///< cells expanded (the goal cell reached is not counted)
};

/// The shortest path from any of `starts` (each at cost 0) to the nearest of
/// `goals`. Both must be free, in-bounds cells of `map` (repeats are fine);
/// empty `starts` or `goals` give Exhausted. Found with length 0 and one cell
/// when a start is a goal.
OctileSearchResult octileSearch(const GridMap& map, const std::vector<GridCell>& starts,
                                const std::vector<GridCell>& goals, CornerCutting rule,
                                const OctileSearchOptions& options = {});

}  // namespace qplan::grid
