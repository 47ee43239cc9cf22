#include "qplan/bridge/policy_planner.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include "planner_query.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_step_core.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

using detail::cellCentre;
using detail::cellOf;
using detail::worldPose;

const char* toString(RolloutEnd end) {
  switch (end) {
    case RolloutEnd::None:
      return "none";
    case RolloutEnd::Goal:
      return "goal";
    case RolloutEnd::InvalidMotion:
      return "invalid_motion";
    case RolloutEnd::MaskBlocked:
      return "mask_blocked";
    case RolloutEnd::Deadlock:
      return "deadlock";
    case RolloutEnd::MaxSteps:
      return "max_steps";
    case RolloutEnd::Terminated:
      return "terminated";
  }
  return "?";
}

PolicyPlannerConfig policyPlannerConfigFromFile(const std::string& config_path,
                                                const std::string& weights_path,
                                                double resolution) {
  Params root = loadConfigFile(config_path);
  PolicyPlannerConfig c;
  c.policy_config_path = config_path;
  c.weights_path = weights_path;
  c.resolution = resolution;
  c.policy = root.child("policy").clone();
  Params env = root.child("environment");
  // The environment's own step limit, as the run used it: `qplan train`
  // writes the config as used with every default filled in, so no second
  // default (or a recomputation of the environment's) is made here.
  if (!env.has("max_steps"))
    env.fail("max_steps",
             "missing: give the config as used (the run folder's config.yaml, written by "
             "qplan train), which holds the environment's step limit");
  c.max_steps = static_cast<int>(env.getIntIn("max_steps", 1, 100000000, /*present*/ 1));
  c.environment = env.clone();
  return c;
}

PolicyPlanner::PolicyPlanner(const ob::SpaceInformationPtr& si, PolicyPlannerConfig config)
    : ob::Planner(si, "PolicyPlanner"), config_(std::move(config)) {
  declareParams();
  loadPlugins();
}

PolicyPlanner::PolicyPlanner(const ob::SpaceInformationPtr& si,
                             std::shared_ptr<const LoadedPolicy> policy, PolicyPlannerConfig config)
    : ob::Planner(si, "PolicyPlanner"), config_(std::move(config)) {
  declareParams();
  if (!policy) throw std::invalid_argument("PolicyPlanner: null LoadedPolicy");
  policy->describeIn(config_);
  core_ = std::make_unique<detail::PolicyStepCore>();
  core_->use(std::move(policy));
}

void PolicyPlanner::declareParams() {
  detectSpaceKind(*si_->getStateSpace());  // throws on an unsupported space
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  specs_.directed = true;
  specs_.provingSolutionNonExistence = false;
  specs_.canReportIntermediateSolutions = false;
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;

  declareParam<std::string>("policy_config", this, &PolicyPlanner::setPolicyConfig,
                            &PolicyPlanner::policyConfig);
  declareParam<std::string>("weights", this, &PolicyPlanner::setWeights, &PolicyPlanner::weights);
  declareParam<int>("max_steps", this, &PolicyPlanner::setMaxSteps, &PolicyPlanner::maxSteps,
                    "1:1:100000");
  declareParam<double>("step_size", this, &PolicyPlanner::setStepSize, &PolicyPlanner::stepSize);
}

PolicyPlanner::~PolicyPlanner() = default;

void PolicyPlanner::setPolicyConfig(const std::string& path) {
  PolicyPlannerConfig c =
      policyPlannerConfigFromFile(path, config_.weights_path, config_.resolution);
  c.origin = config_.origin;
  c.motion_validator_mask = c.motion_validator_mask || config_.motion_validator_mask;
  c.world = config_.world;
  c.plugin_search_path = config_.plugin_search_path;
  c.seed = config_.seed;
  config_ = std::move(c);
  loadPlugins();
}

void PolicyPlanner::setWeights(const std::string& path) {
  config_.weights_path = path;
  loadPlugins();
}

void PolicyPlanner::loadPlugins() {
  if (!core_) core_ = std::make_unique<detail::PolicyStepCore>();
  core_->load(config_, "PolicyPlanner");
}

const grid::ObservationModel& PolicyPlanner::observationModel() const {
  return core_->observationModel();
}

const std::shared_ptr<const LoadedPolicy>& PolicyPlanner::loadedPolicy() const {
  return core_->loadedPolicy();
}

void PolicyPlanner::setup() {
  ob::Planner::setup();
  if (!(config_.resolution > 0.0) || !std::isfinite(config_.resolution))
    throw ConfigError(
        "PolicyPlanner: step_size (the grid resolution): expected a finite value > 0, "
        "got " +
        std::to_string(config_.resolution));
  if (config_.max_steps < 1)
    throw ConfigError("PolicyPlanner: max_steps: expected >= 1, got " +
                      std::to_string(config_.max_steps));
}

void PolicyPlanner::clear() {
  ob::Planner::clear();
  last_end_ = RolloutEnd::None;
  last_poses_.clear();
}

const WorldQuery& PolicyPlanner::worldQuery() {
  return core_->worldQuery(config_, *si_, "PolicyPlanner");
}

ob::PlannerStatus PolicyPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  last_end_ = RolloutEnd::None;
  last_poses_.clear();

  const detail::Query query = detail::readQuery(si_, pdef_, pis_, getName());
  if (!query) return query.status;
  ob::GoalSampleableRegion* const goal = query.goal;
  const ob::State* const start = query.start;
  const SpaceKind kind = query.kind;
  const WorldQuery& world = worldQuery();

  const GridCell goal_cell = cellOf(config_, query.goal_pose.x, query.goal_pose.y);
  const Eigen::Vector2d goal_point = cellCentre(config_, goal_cell);

  const Pose2D start_pose = query.start_pose;
  GridPose pose;
  {
    const GridCell c = cellOf(config_, start_pose.x, start_pose.y);
    pose.x = c.x;
    pose.y = c.y;
    if (kind == SpaceKind::SE2)
      pose.heading = grid::nearestHeading(start_pose.yaw);
    else
      pose.heading = c == goal_cell ? 0 : grid::headingToward(c, goal_cell);
  }

  // The path is the start state, then the lattice poses path_poses_ holds,
  // built once the rollout has ended (so that a step allocates nothing).
  path_poses_.clear();
  double best_distance = std::numeric_limits<double>::infinity();
  std::size_t best_count = 1;
  bool reached = goal->isSatisfied(start, &best_distance);

  ob::State* current = si_->allocState();
  ob::State* next = si_->allocState();
  si_->copyState(current, start);

  // The snapped start.
  poseToState(kind, worldPose(config_, pose), next);
  RolloutEnd end = RolloutEnd::None;
  if (!reached && si_->distance(current, next) > 0.0) {
    if (!si_->checkMotion(current, next)) {
      end = RolloutEnd::InvalidMotion;
    } else {
      path_poses_.push_back(pose);
      std::swap(current, next);
      double d = 0.0;
      reached = goal->isSatisfied(current, &d);
      if (d < best_distance) {
        best_distance = d;
        best_count = 1 + path_poses_.size();
      }
    }
  }
  if (reached) end = RolloutEnd::Goal;
  last_poses_.push_back(pose);

  core_->beginQuery();
  core_->resetMemory();
  core_->markVisited(pose.cell());
  loops_.clear();
  loops_.repeats(pose, core_->visitedCellCount());
  Rng rng(config_.seed);
  int steps = 0;
  while (end == RolloutEnd::None) {
    if (ptc()) {
      end = RolloutEnd::Terminated;
      break;
    }
    if (steps >= config_.max_steps) {
      end = RolloutEnd::MaxSteps;
      break;
    }
    GridPose next_pose;
    const detail::GreedyStep result =
        core_->step(config_, *si_, kind, world, pose, current, goal_point, rng, next, &next_pose);
    if (result == detail::GreedyStep::MaskBlocked) {
      end = RolloutEnd::MaskBlocked;
      break;
    }
    ++steps;
    if (result == detail::GreedyStep::InvalidMotion) {
      end = RolloutEnd::InvalidMotion;
      break;
    }
    // A turn in place on R2 (no yaw) leaves the state as it was: not appended twice.
    if (si_->distance(current, next) > 0.0) path_poses_.push_back(next_pose);
    std::swap(current, next);
    pose = next_pose;
    last_poses_.push_back(pose);
    double d = 0.0;
    if (goal->isSatisfied(current, &d)) {
      best_distance = d;
      best_count = 1 + path_poses_.size();
      end = RolloutEnd::Goal;
      break;
    }
    if (d < best_distance) {
      best_distance = d;
      best_count = 1 + path_poses_.size();
    }
    core_->markVisited(pose.cell());
    if (loops_.repeats(pose, core_->visitedCellCount())) {
      end = RolloutEnd::Deadlock;
      break;
    }
  }
  last_end_ = end;

  // The whole path at the goal; otherwise the prefix ending at the state
  // closest to the goal (by index: a deadlocked rollout revisits positions,
  // so OMPL's keepBefore could cut elsewhere).
  const std::size_t count = end == RolloutEnd::Goal ? 1 + path_poses_.size() : best_count;
  auto path = std::make_shared<og::PathGeometric>(si_);
  path->getStates().reserve(count);
  path->append(start);
  for (std::size_t i = 1; i < count; ++i) {
    poseToState(kind, worldPose(config_, path_poses_[i - 1]), next);
    path->append(next);
  }
  si_->freeState(current);
  si_->freeState(next);
  if (end == RolloutEnd::Goal) {
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  pdef_->addSolutionPath(path, true, best_distance, getName());
  return end == RolloutEnd::Terminated ? ob::PlannerStatus::TIMEOUT
                                       : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

}  // namespace qplan::bridge
