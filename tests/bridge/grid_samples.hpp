#pragma once
// Seeded random grid maps and sampling helpers shared by the bridge tests,
// which compare FCL and OMPL answers with the grid's own.
#include <cmath>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge_test {

/// Size up to max_side, density up to 60%; resolution and origin are drawn
/// too unless `unit_frame` (resolution 1, origin 0).
inline GridMap randomMap(Rng& rng, int max_side, bool unit_frame = false) {
  const int w = rng.uniformInt(1, max_side);
  const int h = rng.uniformInt(1, max_side);
  static const double kResolutions[] = {1.0, 0.05, 0.5, 2.0};
  const double res = unit_frame ? 1.0 : kResolutions[rng.uniformInt(0, 3)];
  const Eigen::Vector2d origin =
      unit_frame ? Eigen::Vector2d(0.0, 0.0)
                 : Eigen::Vector2d(rng.uniformInt(-20, 20) * 0.5, rng.uniformInt(-20, 20) * 0.5);
  GridMap map(w, h, res, origin);
  const double density = rng.uniform01() * 0.6;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) map.setOccupied(x, y, rng.bernoulli(density));
  return map;
}

/// True within 1e-6 cells of a cell edge, where the grid's half-open cells and
/// FCL's closed boxes may legitimately disagree.
inline bool nearCellEdge(const GridMap& map, const Eigen::Vector2d& p) {
  const Eigen::Vector2d local = (p - map.origin()) / map.resolution();
  return std::fabs(local.x() - std::round(local.x())) < 1e-6 ||
         std::fabs(local.y() - std::round(local.y())) < 1e-6;
}

inline std::vector<GridCell> freeCells(const GridMap& map) {
  std::vector<GridCell> cells;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (!map.occupied(x, y)) cells.push_back({x, y});
  return cells;
}

}  // namespace qplan::bridge_test
