#include "qplan/bridge/grid_astar_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/grid/shortest_path.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {
namespace {

const double kSqrt2 = std::sqrt(2.0);

enum class SearchEnd { Found, Exhausted, Terminated };

struct SearchResult {
  SearchEnd end = SearchEnd::Exhausted;
  std::vector<GridCell> cells;  // start cell first
  double length = 0.0;          // cells
};

// Multi-source, multi-goal A* with the octile heuristic (the minimum over the
// goals: admissible and consistent). `starts` and `goals` are free, in-bounds
// cells. `stop` is polled every kTerminationCheckPeriod expansions; `counter`
// receives the expansions as they happen (read concurrently by OMPL's
// benchmark progress thread).
SearchResult search(const GridMap& map, const std::vector<GridCell>& starts,
                    const std::vector<GridCell>& goals, CornerCutting rule,
                    const std::function<bool()>& stop, std::atomic<std::uint64_t>& counter) {
  const int width = map.width();
  const std::size_t cells = static_cast<std::size_t>(width) * map.height();
  const auto index = [width](int x, int y) { return static_cast<std::size_t>(y) * width + x; };
  const auto heuristic = [&goals](int x, int y) {
    double best = std::numeric_limits<double>::infinity();
    for (const GridCell& g : goals) {
      const int dx = std::abs(g.x - x), dy = std::abs(g.y - y);
      const double h = (dx + dy) + (kSqrt2 - 2.0) * std::min(dx, dy);
      best = std::min(best, h);
    }
    return best;
  };

  std::vector<double> g(cells, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(cells, -1);
  std::vector<std::uint8_t> is_goal(cells, 0);
  std::vector<std::uint8_t> closed(cells, 0);
  for (const GridCell& c : goals) is_goal[index(c.x, c.y)] = 1;

  // (f, -g, cell): lowest f first, ties toward the deeper node, then the lower
  // index, so the search is deterministic.
  using Item = std::tuple<double, double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const GridCell& s : starts) {
    const std::size_t i = index(s.x, s.y);
    if (g[i] == 0.0) continue;
    g[i] = 0.0;
    open.push({heuristic(s.x, s.y), -0.0, i});
  }

  SearchResult result;
  std::uint64_t expanded = 0;
  while (!open.empty()) {
    const auto [f, neg_g, at] = open.top();
    open.pop();
    // Stale entry, or a cell already expanded: with the consistent octile
    // heuristic the first expansion is optimal, and reopening would only chase
    // rounding differences between equal-length step orders (1 ulp).
    if (-neg_g > g[at] || closed[at]) continue;
    closed[at] = 1;
    if (is_goal[at]) {
      result.end = SearchEnd::Found;
      result.length = g[at];
      for (std::int64_t c = static_cast<std::int64_t>(at); c >= 0;
           c = parent[static_cast<std::size_t>(c)])
        result.cells.push_back({static_cast<int>(static_cast<std::size_t>(c) % width),
                                static_cast<int>(static_cast<std::size_t>(c) / width)});
      std::reverse(result.cells.begin(), result.cells.end());
      return result;
    }
    ++expanded;
    counter.store(expanded, std::memory_order_relaxed);
    if (expanded % GridAStarPlanner::kTerminationCheckPeriod == 0 && stop && stop()) {
      result.end = SearchEnd::Terminated;
      return result;
    }
    const double d = g[at];
    grid::forEachOctileStep(map, static_cast<int>(at % width), static_cast<int>(at / width), rule,
                            [&, at = at](int nx, int ny, double cost) {
                              const double nd = d + cost;
                              const std::size_t next = index(nx, ny);
                              if (!closed[next] && nd < g[next]) {
                                g[next] = nd;
                                parent[next] = static_cast<std::int64_t>(at);
                                open.push({nd + heuristic(nx, ny), -nd, next});
                              }
                            });
  }
  result.end = SearchEnd::Exhausted;
  return result;
}

GridCell cellOfState(const GridMap& map, SpaceKind kind, const ob::State* state) {
  const Pose2D p = stateToPose(kind, state);
  return map.cellAt(Eigen::Vector2d(p.x, p.y));
}

}  // namespace

std::optional<OctileGridPath> octileAStar(const GridMap& map, GridCell start, GridCell goal,
                                          CornerCutting rule) {
  if (map.occupied(start) || map.occupied(goal)) return std::nullopt;
  std::atomic<std::uint64_t> expansions{0};
  SearchResult r = search(map, {start}, {goal}, rule, {}, expansions);
  if (r.end != SearchEnd::Found) return std::nullopt;
  OctileGridPath path;
  path.cells = std::move(r.cells);
  path.length = r.length;
  path.expansions = expansions.load(std::memory_order_relaxed);
  return path;
}

GridAStarPlanner::GridAStarPlanner(const ob::SpaceInformationPtr& si,
                                   std::shared_ptr<const GridMap> map, CornerCutting rule)
    : ob::Planner(si, "GridAStar"), map_(std::move(map)), rule_(rule) {
  if (!si) throw std::invalid_argument("GridAStarPlanner: null SpaceInformation");
  if (!map_) throw std::invalid_argument("GridAStarPlanner: null map");
  detectSpaceKind(*si->getStateSpace());  // throws on an unsupported space
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.multithreaded = false;
  // Only when the goal region excludes the goal cell's centre.
  specs_.approximateSolutions = true;
  // The octile optimum on the grid (cell-centre paths), not an anytime planner.
  specs_.optimizingPaths = true;
  // Grid steps are symmetric and the motion validator is never consulted, so
  // a motion's direction is not accounted for.
  specs_.directed = false;
  // An exhausted search proves only that no grid path exists (a continuous
  // path may exist for robots the grid does not model), and OMPL 1.5 has no
  // status to report a proof: ABORT.
  specs_.provingSolutionNonExistence = false;
  specs_.canReportIntermediateSolutions = false;
  addPlannerProgressProperty("expansions INTEGER", [this] { return std::to_string(expansions()); });
}

void GridAStarPlanner::clear() {
  ob::Planner::clear();
  expansions_.store(0, std::memory_order_relaxed);
  last_cells_.clear();
  last_length_ = 0.0;
}

ob::PlannerStatus GridAStarPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  expansions_.store(0, std::memory_order_relaxed);
  last_cells_.clear();
  last_length_ = 0.0;
  const SpaceKind kind = detectSpaceKind(*si_->getStateSpace());
  const GridMap& map = *map_;

  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr || !goal->canSample()) {
    OMPL_ERROR("%s: the goal must be a sampleable region (e.g. GoalState)", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }

  // Start states are read directly (not through PlannerInputStates, which
  // would run the validity checker on them): the grid decides.
  std::vector<GridCell> starts;
  const ob::State* first_start = nullptr;
  for (unsigned int i = 0; i < pdef_->getStartStateCount(); ++i) {
    const ob::State* s = pdef_->getStartState(i);
    const GridCell c = cellOfState(map, kind, s);
    if (map.occupied(c)) continue;
    if (first_start == nullptr) first_start = s;
    starts.push_back(c);
  }
  if (starts.empty()) {
    OMPL_ERROR("%s: no start state on a free cell of the map", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }

  std::vector<GridCell> goals;
  {
    const unsigned int n = std::min<unsigned int>(goal->maxSampleCount(), kMaxGoalSamples);
    ob::State* sample = si_->allocState();
    for (unsigned int i = 0; i < n; ++i) {
      goal->sampleGoal(sample);
      const GridCell c = cellOfState(map, kind, sample);
      if (!map.occupied(c) && std::find(goals.begin(), goals.end(), c) == goals.end())
        goals.push_back(c);
    }
    si_->freeState(sample);
  }
  if (goals.empty()) {
    OMPL_ERROR("%s: no goal sample on a free cell of the map", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }

  const SearchResult r = search(
      map, starts, goals, rule_, [&ptc] { return ptc.eval(); }, expansions_);
  if (r.end == SearchEnd::Terminated) return ob::PlannerStatus::TIMEOUT;
  if (r.end == SearchEnd::Exhausted) {
    OMPL_INFORM("%s: no grid path (%llu cells expanded)", getName().c_str(),
                static_cast<unsigned long long>(expansions()));
    return ob::PlannerStatus::ABORT;
  }

  auto path = std::make_shared<og::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  const double start_yaw = stateToPose(kind, first_start).yaw;
  double yaw = start_yaw;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    if (i + 1 < r.cells.size())
      yaw = std::atan2(r.cells[i + 1].y - r.cells[i].y, r.cells[i + 1].x - r.cells[i].x);
    const Eigen::Vector2d p = map.cellCentre(r.cells[i]);
    poseToState(kind, {p.x(), p.y(), yaw}, state);
    path->append(state);
  }
  si_->freeState(state);

  last_cells_ = r.cells;
  last_length_ = r.length * map.resolution();
  double distance = 0.0;
  const bool satisfied = goal->isSatisfied(path->getState(path->getStateCount() - 1), &distance);
  pdef_->addSolutionPath(path, !satisfied, satisfied ? 0.0 : distance, getName());
  return satisfied ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

}  // namespace qplan::bridge
