#include "qplan/bridge/known_map_planners.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <utility>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

#include "planner_query.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_step_core.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void setSpecs(ob::PlannerSpecs& specs) {
  specs.approximateSolutions = true;
  specs.optimizingPaths = false;
  specs.multithreaded = false;
  specs.directed = true;
  specs.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
}

/// `p` as a state of `si`'s space.
void setPose(const ob::SpaceInformation& si, const Pose2D& p, ob::State* out) {
  poseToState(detectSpaceKind(*si.getStateSpace()), p, out);
}

/// The goal's distance from `state` (the goal's own measure).
double goalDistance(const ob::Goal& goal, const ob::State* state) {
  double d = std::numeric_limits<double>::infinity();
  goal.isSatisfied(state, &d);
  return d;
}

/// A step of `cells` after index `from` that `map` now forbids: an occupied
/// cell, or a diagonal past an occupied side cell (no corner cutting).
bool stepsBlocked(const GridMap& map, const std::vector<GridCell>& cells, std::size_t from) {
  for (std::size_t i = from; i + 1 < cells.size(); ++i) {
    const GridCell a = cells[i], b = cells[i + 1];
    if (map.occupied(b)) return true;
    if (a.x != b.x && a.y != b.y && (map.occupied(b.x, a.y) || map.occupied(a.x, b.y))) return true;
  }
  return false;
}

}  // namespace

BlindExecution::BlindExecution(const ob::SpaceInformationPtr& si, ob::SpaceInformationPtr known_si,
                               ob::PlannerPtr inner)
    : ob::Planner(si, "BlindExecution"), known_si_(std::move(known_si)), inner_(std::move(inner)) {
  if (!inner_ || !known_si_) throw std::invalid_argument("BlindExecution: null planner or world");
  if (detectSpaceKind(*known_si_->getStateSpace()) != detectSpaceKind(*si->getStateSpace()))
    throw std::invalid_argument("BlindExecution: the known and true spaces differ in kind");
  setName("Blind" + inner_->getName());
  setSpecs(specs_);
}

void BlindExecution::setup() {
  ob::Planner::setup();
  if (!known_si_->isSetup()) known_si_->setup();
}

void BlindExecution::clear() {
  ob::Planner::clear();
  inner_->clear();
  stats_ = {};
}

void BlindExecution::getPlannerData(ob::PlannerData& data) const {
  inner_->getPlannerData(data);
}

ob::PlannerStatus BlindExecution::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  stats_ = {};
  const detail::Query query = detail::readQuery(si_, pdef_, pis_, getName());
  if (!query) return query.status;
  const ob::GoalSampleableRegion& goal = *query.goal;
  const SpaceKind kind = query.kind;
  // (1) The plan, on the known map.
  const auto t0 = Clock::now();
  const std::uint64_t checks_before = collisionChecks(*known_si_);
  auto kpdef = std::make_shared<ob::ProblemDefinition>(known_si_);
  ob::ScopedState<> s(known_si_->getStateSpace()), g(known_si_->getStateSpace());
  setPose(*known_si_, query.start_pose, s.get());
  setPose(*known_si_, query.goal_pose, g.get());
  kpdef->setStartAndGoalStates(s, g, query.goal_tolerance);
  inner_->setProblemDefinition(kpdef);
  inner_->setup();
  const ob::PlannerStatus status = inner_->solve(ptc);
  stats_.global_plans = 1;
  stats_.global_seconds = secondsSince(t0);
  stats_.other_world_checks = collisionChecks(*known_si_) - checks_before;
  if (!kpdef->hasSolution()) return status;

  // (2) Executed blind in the true world: up to the first invalid motion.
  const auto t1 = Clock::now();
  const auto* plan = kpdef->getSolutionPath()->as<og::PathGeometric>();
  auto driven = std::make_shared<og::PathGeometric>(si_);
  ob::ScopedState<> prev(si_->getStateSpace()), next(si_->getStateSpace());
  bool collided = false;
  for (std::size_t i = 0; i < plan->getStateCount(); ++i) {
    setPose(*si_, stateToPose(kind, plan->getState(i)), next.get());
    if (i == 0 ? !si_->isValid(next.get()) : false) {
      collided = true;
      break;
    }
    if (i > 0) {
      std::pair<ob::State*, double> last_valid{si_->allocState(), 0.0};
      const bool ok = si_->checkMotion(prev.get(), next.get(), last_valid);
      if (!ok) {
        if (last_valid.second > 0.0) driven->append(last_valid.first);
        si_->freeState(last_valid.first);
        collided = true;
        break;
      }
      si_->freeState(last_valid.first);
    }
    driven->append(next.get());
    si_->copyState(prev.get(), next.get());
  }
  stats_.local_seconds = secondsSince(t1);
  if (driven->getStateCount() == 0) return ob::PlannerStatus::INVALID_START;
  const bool approximate = collided || kpdef->hasApproximateSolution();
  pdef_->addSolutionPath(
      driven, approximate,
      approximate ? goalDistance(goal, driven->getState(driven->getStateCount() - 1)) : 0.0,
      getName());
  return collided ? ob::PlannerStatus(ob::PlannerStatus::APPROXIMATE_SOLUTION) : status;
}

ReplanningGridAStar::ReplanningGridAStar(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const GridMap> known,
                                         std::shared_ptr<const GridMap> truth,
                                         double sensor_range_cells)
    : ob::Planner(si, "ReplanningGridAStar"),
      known_(std::move(known)),
      truth_(std::move(truth)),
      range_(sensor_range_cells) {
  if (!known_ || !truth_) throw std::invalid_argument("ReplanningGridAStar: null map");
  SensedMap check(*known_, truth_, range_);  // throws on a grid mismatch or a bad range
  setSpecs(specs_);
}

void ReplanningGridAStar::clear() {
  ob::Planner::clear();
  stats_ = {};
}

ob::PlannerStatus ReplanningGridAStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  stats_ = {};
  const detail::Query query = detail::readQuery(si_, pdef_, pis_, getName());
  if (!query) return query.status;
  const SpaceKind kind = query.kind;
  GridCell cell = known_->cellAt({query.start_pose.x, query.start_pose.y});
  const GridCell goal_cell = known_->cellAt({query.goal_pose.x, query.goal_pose.y});
  if (known_->occupied(cell) || truth_->occupied(cell)) return ob::PlannerStatus::INVALID_START;
  if (known_->occupied(goal_cell)) return ob::PlannerStatus::INVALID_GOAL;

  SensedMap belief(*known_, truth_, range_);
  auto driven = std::make_shared<og::PathGeometric>(si_);
  ob::ScopedState<> current(si_->getStateSpace()), next(si_->getStateSpace());
  si_->copyState(current.get(), query.start);
  driven->append(current.get());
  const auto t_start = Clock::now();
  belief.sense(known_->cellCentre(cell));
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
  bool reached = cell == goal_cell;
  while (!reached && status == ob::PlannerStatus::UNKNOWN) {
    if (ptc()) {
      status = ob::PlannerStatus::TIMEOUT;
      break;
    }
    const auto t_plan = Clock::now();
    const auto plan = octileAStar(belief.belief(), cell, goal_cell);
    ++stats_.global_plans;
    stats_.global_seconds += secondsSince(t_plan);
    if (!plan) {
      status = ob::PlannerStatus::ABORT;
      break;
    }
    for (std::size_t i = 1; i < plan->cells.size(); ++i) {
      if (ptc()) {
        status = ob::PlannerStatus::TIMEOUT;
        break;
      }
      const Eigen::Vector2d c = known_->cellCentre(plan->cells[i]);
      const Pose2D from = stateToPose(kind, current.get());
      poseToState(kind, {c.x(), c.y(), std::atan2(c.y() - from.y, c.x() - from.x)}, next.get());
      if (!si_->checkMotion(current.get(), next.get())) {
        status = ob::PlannerStatus::APPROXIMATE_SOLUTION;
        break;
      }
      driven->append(next.get());
      si_->copyState(current.get(), next.get());
      cell = plan->cells[i];
      if (cell == goal_cell) {
        reached = true;
        break;
      }
      if (belief.sense(c) == 0) continue;
      if (stepsBlocked(belief.belief(), plan->cells, i)) break;  // re-plan from here
    }
  }
  stats_.local_seconds = std::max(0.0, secondsSince(t_start) - stats_.global_seconds);
  if (reached) {
    pdef_->addSolutionPath(driven, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (driven->getStateCount() > 1)
    pdef_->addSolutionPath(driven, true,
                           goalDistance(*query.goal, driven->getState(driven->getStateCount() - 1)),
                           getName());
  return status;
}

}  // namespace qplan::bridge
