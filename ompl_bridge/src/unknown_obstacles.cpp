#include "qplan/bridge/unknown_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace qplan::bridge {

namespace {

int chebyshev(GridCell a, GridCell b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
}

}  // namespace

TrueWorld placeNewObstacles(const GridMap& known, GridCell start, GridCell goal,
                            const NewObstacleSettings& settings) {
  if (settings.count < 0) throw std::invalid_argument("placeNewObstacles: count must be >= 0");
  const auto optimal = octileAStar(known, start, goal);
  if (!optimal) throw std::invalid_argument("placeNewObstacles: the goal is unreachable");
  TrueWorld world{known, {}, optimal->length};
  std::vector<GridCell> candidates;
  if (settings.placement == NewObstacleSettings::Placement::OnPath) {
    candidates = optimal->cells;
  } else {
    for (int y = 0; y < known.height(); ++y)
      for (int x = 0; x < known.width(); ++x)
        if (!known.occupied(x, y)) candidates.push_back({x, y});
  }
  const auto nearEnd = [&](GridCell c) {
    return chebyshev(c, start) <= settings.end_clearance ||
           chebyshev(c, goal) <= settings.end_clearance;
  };
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(), nearEnd), candidates.end());
  Rng rng(settings.seed);
  while (static_cast<int>(world.added.size()) < settings.count && !candidates.empty()) {
    const auto i =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(candidates.size()) - 1));
    const GridCell c = candidates[i];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(i));
    world.map.setOccupied(c.x, c.y, true);
    const auto detour = maps::octileShortestPath(world.map, start, goal);
    if (!detour ||
        (settings.max_detour_cells && *detour > optimal->length + *settings.max_detour_cells)) {
      world.map.setOccupied(c.x, c.y, false);
      continue;
    }
    world.added.push_back(c);
    world.optimal_cells = *detour;
  }
  return world;
}

SensedMap::SensedMap(const GridMap& known, std::shared_ptr<const GridMap> truth, double range_cells)
    : belief_(known), truth_(std::move(truth)), range_cells_(range_cells) {
  if (!truth_ || truth_->width() != known.width() || truth_->height() != known.height() ||
      truth_->resolution() != known.resolution() || truth_->origin() != known.origin())
    throw std::invalid_argument("SensedMap: the true world must match the known map's grid");
  if (!(range_cells >= 0.0)) throw std::invalid_argument("SensedMap: range_cells must be >= 0");
}

int SensedMap::sense(const Eigen::Vector2d& p) {
  const double res = belief_.resolution();
  const double range = range_cells_ * res + 1e-9;
  const GridCell lo = belief_.cellAt(p - Eigen::Vector2d(range, range));
  const GridCell hi = belief_.cellAt(p + Eigen::Vector2d(range, range));
  int added = 0;
  for (int y = std::max(lo.y, 0); y <= std::min(hi.y, belief_.height() - 1); ++y)
    for (int x = std::max(lo.x, 0); x <= std::min(hi.x, belief_.width() - 1); ++x) {
      if (!truth_->occupied(x, y) || belief_.occupied(x, y)) continue;
      const Eigen::Vector2d c = belief_.cellCentre({x, y});
      if (std::max(std::abs(p.x() - c.x()), std::abs(p.y() - c.y())) > range) continue;
      belief_.setOccupied(x, y, true);
      ++added;
    }
  return added;
}

}  // namespace qplan::bridge
