#include "qplan/bridge/grid_astar_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "planner_query.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/grid/octile_search.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {
namespace {

GridCell cellOfState(const GridMap& map, SpaceKind kind, const ob::State* state) {
  const Pose2D p = stateToPose(kind, state);
  return map.cellAt(Eigen::Vector2d(p.x, p.y));
}

}  // namespace

std::optional<OctileGridPath> octileAStar(const GridMap& map, GridCell start, GridCell goal,
                                          CornerCutting rule) {
  if (map.occupied(start) || map.occupied(goal)) return std::nullopt;
  grid::OctileSearchResult r = grid::octileSearch(map, {start}, {goal}, rule);
  if (r.end != grid::OctileSearchEnd::Found) return std::nullopt;
  OctileGridPath path;
  path.cells = std::move(r.cells);
  path.length = r.length;
  path.expansions = r.expansions;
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

  ob::GoalSampleableRegion* const goal = detail::sampleableGoal(*pdef_, getName());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;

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

  grid::OctileSearchOptions options;
  options.stop = [&ptc] { return ptc.eval(); };
  options.stop_check_period = kTerminationCheckPeriod;
  options.expansions = &expansions_;
  const grid::OctileSearchResult r = grid::octileSearch(map, starts, goals, rule_, options);
  if (r.end == grid::OctileSearchEnd::Stopped) return ob::PlannerStatus::TIMEOUT;
  if (r.end == grid::OctileSearchEnd::Exhausted) {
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
