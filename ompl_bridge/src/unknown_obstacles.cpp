#include "qplan/bridge/unknown_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace qplan::bridge {

namespace {

int chebyshev(GridCell a, GridCell b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
}

/// The candidates not drawn yet, in their original order: the i-th of them
/// in O(log n) (a Fenwick tree of 0/1 counts), so that drawing without
/// replacement picks the same cell as erasing from a vector would, without
/// its O(n) erase per draw.
class RemainingCandidates {
 public:
  explicit RemainingCandidates(std::size_t n) : tree_(n + 1, 0), size_(n) {
    for (std::size_t i = 1; i <= n; ++i) {
      tree_[i] += 1;
      const std::size_t parent = i + (i & (~i + 1));
      if (parent <= n) tree_[parent] += tree_[i];
    }
    while (top_ * 2 <= n) top_ *= 2;
  }
  std::size_t size() const { return size_; }
  /// Removes the `k`-th remaining candidate (0-based) and returns its index.
  std::size_t take(std::size_t k) {
    std::size_t at = 0;  // the last position whose prefix count is <= k
    for (std::size_t step = top_; step > 0; step /= 2) {
      if (at + step < tree_.size() && static_cast<std::size_t>(tree_[at + step]) <= k) {
        at += step;
        k -= static_cast<std::size_t>(tree_[at]);
      }
    }
    for (std::size_t i = at + 1; i < tree_.size(); i += i & (~i + 1)) tree_[i] -= 1;
    --size_;
    return at;  // 0-based index of position at + 1
  }

 private:
  std::vector<int> tree_;
  std::size_t size_;
  std::size_t top_ = 1;
};

}  // namespace

TrueWorld placeNewObstacles(const GridMap& known, GridCell start, GridCell goal,
                            const NewObstacleSettings& settings) {
  if (settings.count < 0 || settings.count > kMaxNewObstacles)
    throw std::invalid_argument("placeNewObstacles: count must be in 0.." +
                                std::to_string(kMaxNewObstacles));
  const auto optimal = octileAStar(known, start, goal);
  if (!optimal) throw std::invalid_argument("placeNewObstacles: the goal is unreachable");
  TrueWorld world{known, {}, optimal->length};
  const std::uint64_t cells =
      static_cast<std::uint64_t>(known.width()) * static_cast<std::uint64_t>(known.height());
  world.max_searches = static_cast<int>(std::min<std::uint64_t>(
      std::max<std::uint64_t>(1, settings.max_searched_cells / std::max<std::uint64_t>(cells, 1)),
      std::numeric_limits<int>::max()));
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
  // The cells the current true optimum needs free: its own, and both side
  // cells of each diagonal step (no corner cutting). Any other cell leaves
  // it valid, hence optimal.
  std::vector<bool> on_path(static_cast<std::size_t>(cells), false);
  const auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(known.width()) +
           static_cast<std::size_t>(x);
  };
  const auto mark = [&](const std::vector<GridCell>& path, bool value) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      on_path[at(path[i].x, path[i].y)] = value;
      if (i == 0) continue;
      const GridCell a = path[i - 1], b = path[i];
      if (a.x != b.x && a.y != b.y) {
        on_path[at(b.x, a.y)] = value;
        on_path[at(a.x, b.y)] = value;
      }
    }
  };
  std::vector<GridCell> path = optimal->cells;
  mark(path, true);
  Rng rng(settings.seed);
  RemainingCandidates remaining(candidates.size());
  while (static_cast<int>(world.added.size()) < settings.count && remaining.size() > 0) {
    const auto k =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(remaining.size()) - 1));
    const GridCell c = candidates[remaining.take(k)];
    if (!on_path[at(c.x, c.y)]) {
      world.map.setOccupied(c.x, c.y, true);
      world.added.push_back(c);
      continue;
    }
    if (world.searches >= world.max_searches) {
      world.search_limit_reached = true;
      break;
    }
    ++world.searches;
    world.map.setOccupied(c.x, c.y, true);
    auto detour = octileAStar(world.map, start, goal);
    if (!detour || (settings.max_detour_cells &&
                    detour->length > optimal->length + *settings.max_detour_cells)) {
      world.map.setOccupied(c.x, c.y, false);
      continue;
    }
    mark(path, false);
    path = std::move(detour->cells);
    mark(path, true);
    world.added.push_back(c);
  }
  // The optimum as maps::octileShortestPath measures it (the bench's yardstick).
  if (!world.added.empty()) world.optimal_cells = *maps::octileShortestPath(world.map, start, goal);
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
