#include "qplan/grid/shortest_path.hpp"

#include <algorithm>
#include <limits>
#include <queue>

#include "qplan/grid/motion.hpp"

namespace qplan::grid {

namespace {

struct Search {
  std::vector<double> dist;
  std::vector<int> parent;  // state index of predecessor, -1 for the start
  int goal_state = -1;
};

Search dijkstra(const GridMap& map, const GridPose& start, GridCell goal, CornerCutting rule,
                bool keep_parents) {
  const int w = map.width();
  auto index = [w](const GridPose& p) { return (p.y * w + p.x) * kHeadings + p.heading; };
  const std::size_t states = static_cast<std::size_t>(w) * map.height() * kHeadings;
  Search s;
  s.dist.assign(states, std::numeric_limits<double>::infinity());
  if (keep_parents) s.parent.assign(states, -1);
  if (map.occupied(start.x, start.y) || map.occupied(goal)) return s;

  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  s.dist[index(start)] = 0.0;
  open.emplace(0.0, index(start));
  while (!open.empty()) {
    const auto [d, state] = open.top();
    open.pop();
    if (d > s.dist[state]) continue;
    const GridPose pose{(state / kHeadings) % w, (state / kHeadings) / w, state % kHeadings};
    if (pose.cell() == goal) {
      s.goal_state = state;
      return s;
    }
    for (int a = 0; a < kActions; ++a) {
      if (stepCollides(map, pose, a, rule)) continue;
      const GridPose next = kinematicStep(pose, a);
      const int ni = index(next);
      const double nd = d + stepLength(next.heading);
      if (nd < s.dist[ni]) {
        s.dist[ni] = nd;
        if (keep_parents) s.parent[ni] = state;
        open.emplace(nd, ni);
      }
    }
  }
  return s;
}

}  // namespace

std::optional<double> motionModelOptimalLength(const GridMap& map, const GridPose& start,
                                               GridCell goal, CornerCutting rule) {
  const Search s = dijkstra(map, start, goal, rule, false);
  if (s.goal_state < 0) return std::nullopt;
  return s.dist[s.goal_state];
}

std::optional<OptimalPath> motionModelOptimum(const GridMap& map, const GridPose& start,
                                              GridCell goal, CornerCutting rule) {
  const Search s = dijkstra(map, start, goal, rule, true);
  if (s.goal_state < 0) return std::nullopt;
  OptimalPath path;
  path.length = s.dist[s.goal_state];
  for (int state = s.goal_state; s.parent[state] >= 0; state = s.parent[state]) {
    const int prev = s.parent[state];
    // Recover the action from the heading change: h' = h + 1 - a.
    const int action = wrapHeading(prev % kHeadings + 1 - state % kHeadings);
    path.actions.push_back(action);
  }
  std::reverse(path.actions.begin(), path.actions.end());
  return path;
}

std::optional<int> motionModelMinSteps(const GridMap& map, const GridPose& start, GridCell goal,
                                       CornerCutting rule) {
  if (map.occupied(start.x, start.y) || map.occupied(goal)) return std::nullopt;
  if (start.cell() == goal) return 0;
  const int w = map.width();
  auto index = [w](const GridPose& p) { return (p.y * w + p.x) * kHeadings + p.heading; };
  std::vector<int> depth(static_cast<std::size_t>(w) * map.height() * kHeadings, -1);
  std::vector<int> frontier{index(start)};
  depth[index(start)] = 0;
  for (std::size_t head = 0; head < frontier.size(); ++head) {
    const int state = frontier[head];
    const GridPose pose{(state / kHeadings) % w, (state / kHeadings) / w, state % kHeadings};
    for (int a = 0; a < kActions; ++a) {
      if (stepCollides(map, pose, a, rule)) continue;
      const GridPose next = kinematicStep(pose, a);
      if (next.cell() == goal) return depth[state] + 1;
      const int ni = index(next);
      if (depth[ni] < 0) {
        depth[ni] = depth[state] + 1;
        frontier.push_back(ni);
      }
    }
  }
  return std::nullopt;
}

bool ReachabilityChecker::reachable(const GridMap& map, const GridPose& start, GridCell goal,
                                    CornerCutting rule) {
  if (map.occupied(start.x, start.y) || map.occupied(goal)) return false;
  if (start.cell() == goal) return true;
  const int w = map.width();
  const std::size_t states = static_cast<std::size_t>(w) * map.height() * kHeadings;
  if (visited_stamp_.size() != states) {
    visited_stamp_.assign(states, 0);
    stamp_ = 0;
  }
  if (++stamp_ == 0) {  // wrapped: clear once every 4 billion calls
    std::fill(visited_stamp_.begin(), visited_stamp_.end(), 0);
    stamp_ = 1;
  }
  auto index = [w](const GridPose& p) { return (p.y * w + p.x) * kHeadings + p.heading; };
  frontier_.clear();
  frontier_.push_back(index(start));
  visited_stamp_[index(start)] = stamp_;
  for (std::size_t head = 0; head < frontier_.size(); ++head) {
    const int state = frontier_[head];
    const GridPose pose{(state / kHeadings) % w, (state / kHeadings) / w, state % kHeadings};
    for (int a = 0; a < kActions; ++a) {
      if (stepCollides(map, pose, a, rule)) continue;
      const GridPose next = kinematicStep(pose, a);
      if (next.cell() == goal) return true;
      const int ni = index(next);
      if (visited_stamp_[ni] != stamp_) {
        visited_stamp_[ni] = stamp_;
        frontier_.push_back(ni);
      }
    }
  }
  return false;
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
