#pragma once
// Start/goal tasks drawn at random on any GridMap: the task sets of maps that
// come without a MovingAI .scen (ROS map_server maps, OMPL mazes and text
// grids, or a MovingAI map of one's own). How tasks are drawn and checked, and
// why the grid rule is exact for the bench's robots: docs/ompl-bridge.md,
// "qplan bench" (drawReachableTasks).
//
// The robot is a disc of `robot_radius` cells standing on cell centres; a cell
// is free for it when the disc centred on the cell's centre overlaps no
// occupied cell and stays on the map (robotFreeCells). A drawn task's optimum
// is maps::octileShortestPath's (8-connected, √2 diagonals,
// CornerCutting::Forbid) on the robot-free cells, exact below 0.5 cells.
//
// Determinism: the draw uses qplan's Rng (xoshiro256**) seeded with `seed`,
// never a standard distribution, so a seed gives the same tasks with any
// standard library. Thread safety: calls share no state and may run
// concurrently.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "qplan/grid/grid_map.hpp"

namespace qplan::maps {

/// One drawn task, in the map's cell coordinates (y up).
struct DrawnTask {
  GridCell start;
  GridCell goal;
  double optimal_cells = 0.0;  ///< octile shortest path, no corner cutting, in cells
};

struct TaskDrawSpec {
  std::int64_t count = 1;     ///< tasks wanted, >= 1
  std::uint64_t seed = 0;     ///< Rng seed
  double min_distance = 0.0;  ///< cells: Euclidean distance between start and goal centres
  double robot_radius = 0.0;  ///< cells, >= 0
};

/// Draws are bounded: at most max(kMinTaskDraws, kTaskDrawsPerTask * count)
/// candidate pairs, so a map without two connected free cells far enough
/// apart ends the draw instead of looping.
inline constexpr std::int64_t kTaskDrawsPerTask = 200;
inline constexpr std::int64_t kMinTaskDraws = 2000;

struct TaskDraw {
  std::vector<DrawnTask> tasks;  ///< in draw order; fewer than count when draws ran out
  std::int64_t draws = 0;        ///< candidate pairs drawn
  std::int64_t max_draws = 0;    ///< the bound on draws for this count
  std::size_t free_cells = 0;    ///< cells free for the robot
};

/// Cells free for a disc of `robot_radius` cells centred on the cell centre
/// (see the header comment); the result has the map's size, resolution and
/// origin. Below 0.5 cells it equals `map`.
GridMap robotFreeCells(const GridMap& map, double robot_radius);

/// Draws spec.count distinct (start, goal) pairs uniformly among the cells
/// free for the robot: each candidate start and goal is an independent
/// uniform pick; a pair is kept when start != goal, the pair was not kept
/// before, the centres are at least min_distance apart and
/// octileShortestPath on robotFreeCells(map, robot_radius) joins them. Stops
/// after spec.count tasks or max_draws candidates (fewer than two free cells:
/// no draws). Throws std::invalid_argument on count < 1, a negative or
/// non-finite min_distance or robot_radius.
TaskDraw drawReachableTasks(const GridMap& map, const TaskDrawSpec& spec);

}  // namespace qplan::maps
