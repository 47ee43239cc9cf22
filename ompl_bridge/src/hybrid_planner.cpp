#include "qplan/bridge/hybrid_planner.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "planner_query.hpp"
#include "qplan/bridge/local_policy_stepper.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_step_core.hpp"
#include "qplan/errors.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Eigen::Vector2d xyOf(SpaceKind kind, const ob::State* s) {
  const Pose2D p = stateToPose(kind, s);
  return {p.x, p.y};
}

}  // namespace

std::vector<Eigen::Vector2d> cutPath(const og::PathGeometric& path, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("cutPath: spacing must be > 0");
  std::vector<Eigen::Vector2d> out;
  if (path.getStateCount() == 0) return out;
  const SpaceKind kind = detectSpaceKind(*path.getSpaceInformation()->getStateSpace());
  double carried = 0.0;  // arc length since the last cut
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const Eigen::Vector2d a = xyOf(kind, path.getState(i - 1)), b = xyOf(kind, path.getState(i));
    const double len = (b - a).norm();
    double t = spacing - carried;  // distance along this segment of the next cut
    while (t <= len) {
      out.push_back(a + (b - a) * (t / len));
      t += spacing;
    }
    carried = len - (t - spacing);
  }
  const Eigen::Vector2d end = xyOf(kind, path.getState(path.getStateCount() - 1));
  if (out.empty() || (out.back() - end).norm() > 1e-9) out.push_back(end);
  return out;
}

const char* toString(HybridEnd end) {
  switch (end) {
    case HybridEnd::None:
      return "none";
    case HybridEnd::Goal:
      return "goal";
    case HybridEnd::GlobalPlanFailed:
      return "global_plan_failed";
    case HybridEnd::LocalGaveUp:
      return "local_gave_up";
    case HybridEnd::Terminated:
      return "terminated";
  }
  return "?";
}

const grid::ObservationModel& HybridPlanner::observationModel() const {
  return stepper_->observationModel();
}

HybridPlanner::HybridPlanner(const ob::SpaceInformationPtr& si, PolicyPlannerConfig local,
                             ob::SpaceInformationPtr global_si, HybridSettings settings)
    : HybridPlanner(si, std::move(local), std::move(global_si), settings, 0) {
  // Loaded once, here, so that a bad policy config fails now, not at the
  // first solve; solve() resets its per-run memory.
  stepper_ = std::make_unique<LocalPolicyStepper>(si, local_);
}

HybridPlanner::HybridPlanner(const ob::SpaceInformationPtr& si,
                             std::shared_ptr<const LoadedPolicy> policy, PolicyPlannerConfig local,
                             ob::SpaceInformationPtr global_si, HybridSettings settings)
    : HybridPlanner(si, std::move(local), std::move(global_si), settings, 0) {
  stepper_ = std::make_unique<LocalPolicyStepper>(si, std::move(policy), local_);
  local_ = stepper_->config();
}

// The common part: everything but the stepper.
HybridPlanner::HybridPlanner(const ob::SpaceInformationPtr& si, PolicyPlannerConfig local,
                             ob::SpaceInformationPtr global_si, HybridSettings settings, int)
    : ob::Planner(si, "HybridPlanner"),
      global_si_(global_si ? std::move(global_si) : si),
      local_(std::move(local)),
      settings_(settings),
      global_alloc_([](const PlanningWorld& world) -> ob::PlannerPtr {
        return std::make_shared<og::RRTConnect>(world.si);
      }) {
  const SpaceKind kind = detectSpaceKind(*si->getStateSpace());
  if (detectSpaceKind(*global_si_->getStateSpace()) != kind)
    throw std::invalid_argument("HybridPlanner: the global and local spaces differ in kind");
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  specs_.directed = true;
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  params_.declareParam<double>(
      "waypoint_spacing", [this](double v) { settings_.waypoint_spacing = v; },
      [this] { return settings_.waypoint_spacing; });
  params_.declareParam<int>(
      "max_replans", [this](int v) { settings_.max_replans = v; },
      [this] { return settings_.max_replans; });
  params_.declareParam<double>(
      "global_time", [this](double v) { settings_.global_time = v; },
      [this] { return settings_.global_time; });
}

HybridPlanner::~HybridPlanner() = default;

void HybridPlanner::setup() {
  ob::Planner::setup();
  if (!global_si_->isSetup()) global_si_->setup();
  const auto fail = [](const char* key, const char* expected, double value) {
    throw ConfigError(std::string("HybridPlanner: ") + key + ": expected " + expected + ", got " +
                      std::to_string(value));
  };
  if (!(settings_.waypoint_spacing > 0.0))
    fail("waypoint_spacing", "> 0 cells", settings_.waypoint_spacing);
  if (!(settings_.budget_factor > 0.0)) fail("budget_factor", "> 0", settings_.budget_factor);
  if (settings_.goal_budget < 0) fail("goal_budget", ">= 0 steps", settings_.goal_budget);
  if (settings_.max_replans < 0) fail("max_replans", ">= 0", settings_.max_replans);
  if (!(settings_.global_time > 0.0)) fail("global_time", "> 0 seconds", settings_.global_time);
  if (!(settings_.simplify_time >= 0.0))
    fail("simplify_time", ">= 0 seconds", settings_.simplify_time);
}

void HybridPlanner::clear() {
  ob::Planner::clear();
  report_ = {};
}

ob::PlannerStatus HybridPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  report_ = {};
  const detail::Query query = detail::readQuery(si_, pdef_, pis_, getName());
  if (!query) return query.status;
  ob::GoalSampleableRegion* const goal = query.goal;
  const SpaceKind kind = query.kind;

  LocalPolicyStepper& stepper = *stepper_;
  stepper.reset();
  stepper.setTurnInPlace(settings_.turn_in_place);
  ob::ScopedState<> current(si_->getStateSpace()), next(si_->getStateSpace());
  si_->copyState(current.get(), query.start);
  auto driven = std::make_shared<og::PathGeometric>(si_);
  driven->append(current.get());
  double best_distance = std::numeric_limits<double>::infinity();
  std::size_t best_count = 1;
  bool reached = goal->isSatisfied(current.get(), &best_distance);
  ob::PlannerStatus global_status = ob::PlannerStatus::UNKNOWN;
  bool timed_out = false;

  const double cell = local_.resolution;
  const int budget =
      static_cast<int>(std::ceil(settings_.waypoint_spacing * settings_.budget_factor));
  for (int plan = 0; !reached && plan <= settings_.max_replans; ++plan) {
    if (ptc()) {
      timed_out = true;
      break;
    }
    // (1) The global plan on the known map, from where the robot stands;
    // re-plans on what the mapping layer has learnt since.
    const auto global_start = Clock::now();
    const PlanningWorld world =
        plan > 0 && replan_world_ ? replan_world_(*driven) : PlanningWorld{global_si_, known_map_};
    const ob::SpaceInformationPtr& plan_si = world.si;
    if (!plan_si->isSetup()) plan_si->setup();
    // Counted apart unless the global world is the planner's own.
    const bool other_world = plan_si != si_;
    const std::uint64_t checks_before = other_world ? collisionChecks(*plan_si) : 0;
    auto gpdef = std::make_shared<ob::ProblemDefinition>(plan_si);
    gpdef->addStartState(current.get());
    auto ggoal = std::make_shared<ob::GoalState>(plan_si);
    ggoal->setState(query.goal_state->get());
    ggoal->setThreshold(query.goal_tolerance);
    gpdef->setGoal(ggoal);
    ob::PlannerPtr global = global_alloc_(world);
    global->setProblemDefinition(gpdef);
    global->setup();
    ++report_.global_plans;
    global_status = global->solve(ob::plannerOrTerminationCondition(
        ptc, ob::timedPlannerTerminationCondition(settings_.global_time)));
    report_.global_status = global_status.asString();
    const auto endGlobal = [&] {
      report_.global_seconds += secondsSince(global_start);
      if (other_world) report_.global_checks += collisionChecks(*plan_si) - checks_before;
    };
    if (global_status != ob::PlannerStatus::EXACT_SOLUTION) {
      endGlobal();
      break;
    }
    og::PathGeometric path = *gpdef->getSolutionPath()->as<og::PathGeometric>();
    if (settings_.simplify_global) {
      og::PathSimplifier simplifier(plan_si);
      if (settings_.simplify_time > 0.0)
        simplifier.simplify(path,
                            ob::plannerOrTerminationCondition(
                                ptc, ob::timedPlannerTerminationCondition(settings_.simplify_time)),
                            false);
      else
        simplifier.simplifyMax(path);
    }
    endGlobal();
    if (on_global_path_) on_global_path_(path);
    path.interpolate();  // dense states, so the cuts follow the path closely
    const std::vector<Eigen::Vector2d> waypoints = cutPath(path, settings_.waypoint_spacing * cell);
    report_.waypoints += static_cast<int>(waypoints.size());

    // (2) Drive from waypoint to waypoint on the true world.
    const auto local_start = Clock::now();
    for (std::size_t w = 0; w < waypoints.size() && !reached && !timed_out; ++w) {
      const bool last = w + 1 == waypoints.size();
      poseToState(kind, {waypoints[w].x(), waypoints[w].y(), 0.0}, next.get());
      // A waypoint inside an obstacle the known map lacked cannot be reached.
      if (!last && !si_->isValid(next.get())) {
        ++report_.waypoints_skipped;
        continue;
      }
      // A failed waypoint (blocked, deadlock, budget) is given up, not the
      // run: the next one may be reachable from where the robot stands.
      const int limit = budget + (last ? settings_.goal_budget : 0);
      const char* gave_up = "step_budget";
      for (int i = 0; i < limit; ++i) {
        if (ptc()) {
          timed_out = true;
          break;
        }
        const StepOutcome out = stepper.step(current.get(), waypoints[w], next.get());
        if (out.status == StepStatus::Blocked) {
          gave_up = "blocked";
          break;
        }
        if (out.status == StepStatus::Rotated) ++report_.rotations;
        if (si_->distance(current.get(), next.get()) > 0.0) {
          ++report_.policy_steps;
          driven->append(next.get());
          si_->copyState(current.get(), next.get());
          double d = 0.0;
          reached = goal->isSatisfied(current.get(), &d);
          if (d < best_distance) {
            best_distance = d;
            best_count = driven->getStateCount();
          }
          if (reached) break;
        }
        if (out.status == StepStatus::ReachedSubgoal) {
          ++report_.waypoints_reached;
          gave_up = nullptr;
          break;
        }
        if (out.status == StepStatus::Deadlock) {
          gave_up = "deadlock";
          break;
        }
      }
      if (gave_up && !reached && !timed_out) report_.local_end = gave_up;
    }
    report_.local_seconds += secondsSince(local_start);
  }

  report_.end = reached                                              ? HybridEnd::Goal
                : timed_out                                          ? HybridEnd::Terminated
                : global_status != ob::PlannerStatus::EXACT_SOLUTION ? HybridEnd::GlobalPlanFailed
                                                                     : HybridEnd::LocalGaveUp;
  if (reached) {
    pdef_->addSolutionPath(driven, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (driven->getStateCount() == 1 && global_status != ob::PlannerStatus::EXACT_SOLUTION &&
      global_status != ob::PlannerStatus::UNKNOWN)
    return global_status;
  auto best = std::make_shared<og::PathGeometric>(si_);
  for (std::size_t i = 0; i < best_count; ++i) best->append(driven->getState(i));
  pdef_->addSolutionPath(best, true, best_distance, getName());
  return timed_out ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

}  // namespace qplan::bridge
