#include "qplan/grid/octile_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>
#include <tuple>

namespace qplan::grid {
namespace {

/// Calls visit(nx, ny, cost) for each 8-connected step out of cell (x, y)
/// that may be taken: into a free in-bounds cell, and for a diagonal under
/// CornerCutting::Forbid only when both side cells are free.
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

}  // namespace

OctileSearchResult octileSearch(const GridMap& map, const std::vector<GridCell>& starts,
                                const std::vector<GridCell>& goals, CornerCutting rule,
                                const OctileSearchOptions& options) {
  static const double kSqrt2 = std::sqrt(2.0);
  const int width = map.width();
  const std::size_t cells = static_cast<std::size_t>(width) * map.height();
  const auto index = [width](int x, int y) { return static_cast<std::size_t>(y) * width + x; };
  const auto heuristic = [&](int x, int y) {
    if (!options.heuristic) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (const GridCell& g : goals) {
      const int dx = std::abs(g.x - x), dy = std::abs(g.y - y);
      const double h = (dx + dy) + (kSqrt2 - 2.0) * std::min(dx, dy);
      best = std::min(best, h);
    }
    return best;
  };

  std::vector<double> g(cells, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(options.path ? cells : 0, -1);
  std::vector<std::uint8_t> is_goal(cells, 0);
  std::vector<std::uint8_t> closed(cells, 0);
  for (const GridCell& c : goals) is_goal[index(c.x, c.y)] = 1;

  // (f, -g, cell): lowest f first, ties toward the deeper entry, then the
  // lower index.
  using Item = std::tuple<double, double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const GridCell& s : starts) {
    const std::size_t i = index(s.x, s.y);
    if (g[i] == 0.0) continue;
    g[i] = 0.0;
    open.push({heuristic(s.x, s.y), -0.0, i});
  }

  OctileSearchResult result;
  while (!open.empty()) {
    const auto [f, neg_g, at] = open.top();
    open.pop();
    // Stale entry, or a cell already expanded: reopening would only chase
    // rounding differences between equal-length step orders (1 ulp).
    if (-neg_g > g[at] || closed[at]) continue;
    closed[at] = 1;
    if (is_goal[at]) {
      result.end = OctileSearchEnd::Found;
      result.length = g[at];
      if (options.path) {
        for (std::int64_t c = static_cast<std::int64_t>(at); c >= 0;
             c = parent[static_cast<std::size_t>(c)])
          result.cells.push_back({static_cast<int>(static_cast<std::size_t>(c) % width),
                                  static_cast<int>(static_cast<std::size_t>(c) / width)});
        std::reverse(result.cells.begin(), result.cells.end());
      }
      return result;
    }
    ++result.expansions;
    if (options.expansions != nullptr)
      options.expansions->store(result.expansions, std::memory_order_relaxed);
    if (options.stop && result.expansions % options.stop_check_period == 0 && options.stop()) {
      result.end = OctileSearchEnd::Stopped;
      return result;
    }
    const double d = g[at];
    forEachOctileStep(map, static_cast<int>(at % width), static_cast<int>(at / width), rule,
                      [&, at = at](int nx, int ny, double cost) {
                        const double nd = d + cost;
                        const std::size_t next = index(nx, ny);
                        if (!closed[next] && nd < g[next]) {
                          g[next] = nd;
                          if (options.path) parent[next] = static_cast<std::int64_t>(at);
                          open.push({nd + heuristic(nx, ny), -nd, next});
                        }
                      });
  }
  result.end = OctileSearchEnd::Exhausted;
  return result;
}

}  // namespace qplan::grid
