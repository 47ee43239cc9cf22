#include "qplan/grid/shortest_path.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>

#include "qplan/grid/motion.hpp"

namespace qplan::grid {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Lower bounds of the remaining cost from (x, y) to goal: every step moves to
/// one of the 8 neighbours at cost 1 (axis) or sqrt(2) (diagonal), so the
/// octile distance bounds the length and the Chebyshev distance the steps.
/// Both are consistent.
double heuristic(int x, int y, GridCell goal, bool steps) {
  const int dx = std::abs(goal.x - x), dy = std::abs(goal.y - y);
  const int lo = std::min(dx, dy), hi = std::max(dx, dy);
  return steps ? static_cast<double>(hi) : (hi - lo) + std::sqrt(2.0) * lo;
}

}  // namespace

void MotionModelSearch::beginTiles(const GridMap& map) {
  for (const std::size_t t : touched_) tile_of_[t] = -1;
  touched_.clear();
  const int tiles_x = (map.width() + (1 << kTileShift) - 1) >> kTileShift;
  const int tiles_y = (map.height() + (1 << kTileShift) - 1) >> kTileShift;
  const std::size_t tiles = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  if (width_ != map.width() || tile_of_.size() != tiles) tile_of_.assign(tiles, -1);
  width_ = map.width();
  tiles_x_ = tiles_x;
}

double& MotionModelSearch::cost(int x, int y, int heading) {
  const std::size_t tile = static_cast<std::size_t>(y >> kTileShift) * tiles_x_ +
                           static_cast<std::size_t>(x >> kTileShift);
  std::int32_t slot = tile_of_[tile];
  const std::size_t slot_size = kTileCells * kHeadings;
  if (slot < 0) {
    slot = static_cast<std::int32_t>(touched_.size());
    tile_of_[tile] = slot;
    touched_.push_back(tile);
    if (pool_.size() <= static_cast<std::size_t>(slot))
      pool_.push_back(std::make_unique<double[]>(slot_size));
    std::fill_n(pool_[static_cast<std::size_t>(slot)].get(), slot_size, kInf);
  }
  const std::size_t mask = (std::size_t{1} << kTileShift) - 1;
  const std::size_t within =
      ((static_cast<std::size_t>(y) & mask) << kTileShift) + (static_cast<std::size_t>(x) & mask);
  return pool_[static_cast<std::size_t>(slot)]
              [within * kHeadings + static_cast<std::size_t>(heading)];
}

double MotionModelSearch::storedCost(int x, int y, int heading) const {
  if (x < 0 || y < 0 || x >= width_) return kInf;
  const std::size_t tile = static_cast<std::size_t>(y >> kTileShift) * tiles_x_ +
                           static_cast<std::size_t>(x >> kTileShift);
  if (tile >= tile_of_.size()) return kInf;
  const std::int32_t slot = tile_of_[tile];
  if (slot < 0) return kInf;
  const std::size_t mask = (std::size_t{1} << kTileShift) - 1;
  const std::size_t within =
      ((static_cast<std::size_t>(y) & mask) << kTileShift) + (static_cast<std::size_t>(x) & mask);
  return pool_[static_cast<std::size_t>(slot)]
              [within * kHeadings + static_cast<std::size_t>(heading)];
}

std::optional<GridPose> MotionModelSearch::search(const GridMap& map, const GridPose& start,
                                                  GridCell goal, CornerCutting rule, Cost kind,
                                                  ActionSet actions) {
  const int action_count = actionCount(actions);
  beginTiles(map);
  open_.clear();
  if (map.occupied(start.x, start.y) || map.occupied(goal)) return std::nullopt;
  const bool steps = kind == Cost::Steps;
  const auto w = static_cast<std::uint64_t>(map.width());
  auto index = [w](const GridPose& p) {
    return (static_cast<std::uint64_t>(p.y) * w + static_cast<std::uint64_t>(p.x)) * kHeadings +
           static_cast<std::uint64_t>(p.heading);
  };
  if (start.cell() == goal) {
    cost(start.x, start.y, start.heading) = 0.0;
    return start;
  }
  // Lowest f first; on equal f the deeper entry (larger g), then the lower state.
  auto worse = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  };
  cost(start.x, start.y, start.heading) = 0.0;
  open_.push_back({heuristic(start.x, start.y, goal, steps), 0.0, index(start)});
  double best = kInf;
  std::optional<GridPose> best_pose;
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), worse);
    const Entry e = open_.back();
    open_.pop_back();
    // Step counts are exact integers: once the smallest f reaches best, best
    // is the minimum. A length is a floating-point sum whose rounding depends
    // on the order of the steps, and the result must be the smallest such sum
    // over all paths (what a full Dijkstra gives): every path whose sum is
    // below best keeps an open entry with f at most that sum plus rounding
    // (the heuristic is a lower bound), so the search goes on until the
    // smallest f exceeds best by more than any rounding.
    if (steps ? e.f >= best : e.f > best + 1e-6 * best) break;
    const GridPose pose{static_cast<int>((e.state / kHeadings) % w),
                        static_cast<int>((e.state / kHeadings) / w),
                        static_cast<int>(e.state % kHeadings)};
    if (e.g > cost(pose.x, pose.y, pose.heading)) continue;  // superseded
    for (int a = 0; a < action_count; ++a) {
      if (stepCollides(map, pose, a, rule)) continue;
      const GridPose next = kinematicStep(pose, a);
      const double nd = e.g + (steps ? 1.0 : moveLength(pose, a));  // a spin: length 0
      double& stored = cost(next.x, next.y, next.heading);
      if (!(nd < stored)) continue;
      stored = nd;
      if (next.cell() == goal) {  // episodes end on the goal: never expanded
        if (nd < best) {
          best = nd;
          best_pose = next;
        }
        continue;
      }
      open_.push_back({nd + heuristic(next.x, next.y, goal, steps), nd, index(next)});
      std::push_heap(open_.begin(), open_.end(), worse);
    }
  }
  return best_pose;
}

std::optional<double> MotionModelSearch::optimalLength(const GridMap& map, const GridPose& start,
                                                       GridCell goal, CornerCutting rule,
                                                       ActionSet actions) {
  const auto end = search(map, start, goal, rule, Cost::Length, actions);
  if (!end) return std::nullopt;
  return storedCost(end->x, end->y, end->heading);
}

std::optional<OptimalPath> MotionModelSearch::optimum(const GridMap& map, const GridPose& start,
                                                      GridCell goal, CornerCutting rule) {
  const auto end = search(map, start, goal, rule, Cost::Length, ActionSet::Paper3);
  if (!end) return std::nullopt;
  GridPose pose = *end;
  OptimalPath path;
  path.length = storedCost(pose.x, pose.y, pose.heading);
  // Walk back: a predecessor whose stored cost plus the step gives exactly the
  // pose's cost lies on a path of that cost (costs strictly increase along it).
  while (pose != start) {
    const double here = storedCost(pose.x, pose.y, pose.heading);
    bool found = false;
    for (int a = 0; a < kActions && !found; ++a) {
      const GridPose prev{pose.x - kHeadingDx[pose.heading], pose.y - kHeadingDy[pose.heading],
                          wrapHeading(pose.heading - 1 + a)};
      if (prev.cell() == goal || map.occupied(prev.x, prev.y) || stepCollides(map, prev, a, rule))
        continue;
      if (storedCost(prev.x, prev.y, prev.heading) + stepLength(pose.heading) != here) continue;
      path.actions.push_back(a);
      pose = prev;
      found = true;
    }
    if (!found) throw std::logic_error("motionModelOptimum: broken predecessor chain");
  }
  std::reverse(path.actions.begin(), path.actions.end());
  return path;
}

std::optional<int> MotionModelSearch::minSteps(const GridMap& map, const GridPose& start,
                                               GridCell goal, CornerCutting rule,
                                               ActionSet actions) {
  const auto end = search(map, start, goal, rule, Cost::Steps, actions);
  if (!end) return std::nullopt;
  return static_cast<int>(storedCost(end->x, end->y, end->heading));
}

bool MotionModelSearch::reachable(const GridMap& map, const GridPose& start, GridCell goal,
                                  CornerCutting rule, ActionSet actions) {
  const int action_count = actionCount(actions);
  if (map.occupied(start.x, start.y) || map.occupied(goal)) return false;
  if (start.cell() == goal) return true;
  const auto w = static_cast<std::uint64_t>(map.width());
  const std::uint64_t states = w * static_cast<std::uint64_t>(map.height()) * kHeadings;
  seen_.assign((states + 63) / 64, 0);
  auto index = [w](const GridPose& p) {
    return (static_cast<std::uint64_t>(p.y) * w + static_cast<std::uint64_t>(p.x)) * kHeadings +
           static_cast<std::uint64_t>(p.heading);
  };
  auto mark = [this](std::uint64_t i) {
    std::uint64_t& word = seen_[i / 64];
    const std::uint64_t bit = std::uint64_t{1} << (i % 64);
    const bool was = (word & bit) != 0;
    word |= bit;
    return !was;
  };
  // Greedy best-first: the pose nearest the goal (Chebyshev) first. Complete,
  // like breadth-first search, but straight at the goal on open maps.
  auto worse = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    return a.state > b.state;
  };
  open_.clear();
  mark(index(start));
  open_.push_back({heuristic(start.x, start.y, goal, true), 0.0, index(start)});
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), worse);
    const std::uint64_t state = open_.back().state;
    open_.pop_back();
    const GridPose pose{static_cast<int>((state / kHeadings) % w),
                        static_cast<int>((state / kHeadings) / w),
                        static_cast<int>(state % kHeadings)};
    for (int a = 0; a < action_count; ++a) {
      if (stepCollides(map, pose, a, rule)) continue;
      const GridPose next = kinematicStep(pose, a);
      if (next.cell() == goal) return true;
      if (!mark(index(next))) continue;
      open_.push_back({heuristic(next.x, next.y, goal, true), 0.0, index(next)});
      std::push_heap(open_.begin(), open_.end(), worse);
    }
  }
  return false;
}

std::optional<double> motionModelOptimalLength(const GridMap& map, const GridPose& start,
                                               GridCell goal, CornerCutting rule,
                                               ActionSet actions) {
  return MotionModelSearch().optimalLength(map, start, goal, rule, actions);
}

std::optional<OptimalPath> motionModelOptimum(const GridMap& map, const GridPose& start,
                                              GridCell goal, CornerCutting rule) {
  return MotionModelSearch().optimum(map, start, goal, rule);
}

std::optional<int> motionModelMinSteps(const GridMap& map, const GridPose& start, GridCell goal,
                                       CornerCutting rule, ActionSet actions) {
  return MotionModelSearch().minSteps(map, start, goal, rule, actions);
}

std::vector<double> costToGoal(const GridMap& map, GridCell goal, CornerCutting rule) {
  const int w = map.width();
  std::vector<double> cost(static_cast<std::size_t>(w) * map.height() * kHeadings,
                           std::numeric_limits<double>::infinity());
  if (map.occupied(goal)) return cost;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (int h = 0; h < kHeadings; ++h) {
    const int i = (goal.y * w + goal.x) * kHeadings + h;
    cost[static_cast<std::size_t>(i)] = 0.0;
    open.emplace(0.0, i);
  }
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > cost[static_cast<std::size_t>(i)]) continue;
    const int heading = i % kHeadings;
    const int x = (i / kHeadings) % w;
    const int y = (i / kHeadings) / w;
    for (int a = 0; a < kActions; ++a) {
      // The pose that reaches (x, y, heading) with action a.
      const GridPose prev{x - kHeadingDx[heading], y - kHeadingDy[heading],
                          wrapHeading(heading - 1 + a)};
      // Episodes end on the goal cell, so no path passes through it.
      if (map.occupied(prev.x, prev.y) || prev.cell() == goal || stepCollides(map, prev, a, rule))
        continue;
      const auto pi = static_cast<std::size_t>((prev.y * w + prev.x) * kHeadings + prev.heading);
      const double nd = d + stepLength(heading);
      if (nd < cost[pi]) {
        cost[pi] = nd;
        open.emplace(nd, static_cast<int>(pi));
      }
    }
  }
  return cost;
}

}  // namespace qplan::grid
