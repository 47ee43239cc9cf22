// Random reachable start/goal tasks on any GridMap (drawn_tasks.hpp).
#include "qplan/maps/drawn_tasks.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace qplan::maps {

namespace {

/// Distance from point (px, py) to the unit square of cell (cx, cy), in cells.
double distanceToCell(double px, double py, int cx, int cy) {
  const double dx = std::max({cx - px, 0.0, px - (cx + 1.0)});
  const double dy = std::max({cy - py, 0.0, py - (cy + 1.0)});
  return std::hypot(dx, dy);
}

}  // namespace

GridMap robotFreeCells(const GridMap& map, double robot_radius) {
  if (!(robot_radius >= 0.0) || !std::isfinite(robot_radius))
    throw std::invalid_argument("robotFreeCells: robot_radius must be finite and >= 0");
  GridMap out = map;
  // A cell's nearest neighbour square is 0.5 cells from its centre: a disc of
  // radius < 0.5 overlaps no other cell, so nothing changes.
  if (robot_radius < 0.5) return out;
  const int reach = static_cast<int>(std::ceil(robot_radius - 0.5));
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      if (map.occupied(x, y)) continue;
      const double px = x + 0.5, py = y + 0.5;
      bool blocked = false;
      for (int dy = -reach; dy <= reach && !blocked; ++dy)
        for (int dx = -reach; dx <= reach && !blocked; ++dx)
          blocked = map.occupied(x + dx, y + dy) &&  // outside the map counts as occupied
                    distanceToCell(px, py, x + dx, y + dy) < robot_radius;
      if (blocked) out.setOccupied(x, y, true);
    }
  return out;
}

TaskDraw drawReachableTasks(const GridMap& map, const TaskDrawSpec& spec) {
  if (spec.count < 1) throw std::invalid_argument("drawReachableTasks: count must be >= 1");
  if (!(spec.min_distance >= 0.0) || !std::isfinite(spec.min_distance))
    throw std::invalid_argument("drawReachableTasks: min_distance must be finite and >= 0");
  const GridMap free_map = robotFreeCells(map, spec.robot_radius);
  std::vector<GridCell> free;
  for (int y = 0; y < free_map.height(); ++y)
    for (int x = 0; x < free_map.width(); ++x)
      if (!free_map.occupied(x, y)) free.push_back({x, y});

  TaskDraw out;
  out.free_cells = free.size();
  out.max_draws = std::max(kMinTaskDraws, kTaskDrawsPerTask * spec.count);
  if (free.size() < 2) return out;
  Rng rng(spec.seed);
  std::set<std::tuple<int, int, int, int>> kept;
  const double min_distance_sq = spec.min_distance * spec.min_distance;
  while (static_cast<std::int64_t>(out.tasks.size()) < spec.count && out.draws < out.max_draws) {
    ++out.draws;
    const GridCell start = free[rng.uniformIndex(free.size())];
    const GridCell goal = free[rng.uniformIndex(free.size())];
    if (start == goal) continue;
    const double dx = goal.x - start.x, dy = goal.y - start.y;
    if (dx * dx + dy * dy < min_distance_sq) continue;
    if (kept.count({start.x, start.y, goal.x, goal.y})) continue;
    const auto optimal = octileShortestPath(free_map, start, goal, CornerCutting::Forbid);
    if (!optimal) continue;
    kept.insert({start.x, start.y, goal.x, goal.y});
    out.tasks.push_back({start, goal, *optimal});
  }
  return out;
}

}  // namespace qplan::maps
