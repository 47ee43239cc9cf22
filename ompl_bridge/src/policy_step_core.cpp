#include "qplan/bridge/policy_step_core.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>

#include "qplan/bridge/fcl_world.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/normalize.hpp"
#include "qplan/plugin_loader.hpp"

namespace ob = ompl::base;

namespace qplan::bridge::detail {

namespace {

std::string pluginNameOf(Params& section) {
  const std::string name = section.getString("plugin");
  if (name.empty()) section.fail("plugin", "expected a plugin name");
  return name;
}

}  // namespace

GridCell cellOf(const PolicyPlannerConfig& c, double x, double y) {
  return {static_cast<int>(std::floor((x - c.origin.x()) / c.resolution)),
          static_cast<int>(std::floor((y - c.origin.y()) / c.resolution))};
}

Eigen::Vector2d cellCentre(const PolicyPlannerConfig& c, GridCell cell) {
  return c.origin + c.resolution * Eigen::Vector2d(cell.x + 0.5, cell.y + 0.5);
}

Pose2D worldPose(const PolicyPlannerConfig& c, const GridPose& p) {
  const Eigen::Vector2d centre = cellCentre(c, p.cell());
  return {centre.x(), centre.y(), p.heading * M_PI / 4.0};
}

int nearestHeading(double yaw) {
  return grid::wrapHeading(static_cast<int>(std::lround(yaw / (M_PI / 4.0))));
}

ob::PlannerStatus::StatusType readQuery(const ob::ProblemDefinitionPtr& pdef,
                                        ob::PlannerInputStates& pis, const std::string& planner,
                                        ob::GoalSampleableRegion** goal, const ob::State** start) {
  *goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef->getGoal().get());
  if (*goal == nullptr || !(*goal)->canSample()) {
    OMPL_ERROR("%s: the goal must be a sampleable region (e.g. GoalState)", planner.c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  *start = pis.nextStart();
  if (*start == nullptr) {
    OMPL_ERROR("%s: no valid start state", planner.c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  return ob::PlannerStatus::UNKNOWN;
}

PolicyStepCore::PolicyStepCore() = default;
PolicyStepCore::~PolicyStepCore() = default;

void PolicyStepCore::load(const PolicyPlannerConfig& config, const std::string& owner) {
  const PluginLoader loader =
      config.plugin_search_path.empty() ? PluginLoader() : PluginLoader(config.plugin_search_path);
  Params sensor_section = config.sensor.clone();
  const std::string sensor_name = pluginNameOf(sensor_section);
  auto sensor = loader.create<Sensor>(sensor_name);
  configurePlugin(sensor_name, sensor_section, [&] { sensor->configure(sensor_section); });
  SensorSpec spec = sensor->spec();
  std::vector<int> action_features;
  if (config.sensor_rule_mask)
    action_features =
        requireFeatureRole(spec, feature_role::kBlockedAction, grid::kActions,
                           owner + ": mask sensor_rule (sensor '" + sensor_name + "')");

  Params policy_section = config.policy.clone();
  const std::string policy_name = pluginNameOf(policy_section);
  auto policy = loader.create<Policy>(policy_name);
  DiscreteSpace actions;
  actions.n = grid::kActions;
  actions.names = {"turn_left", "forward", "turn_right"};
  const int sensor_dim = spec.features.dim();
  if (config.memory_patch_radius < 0 || config.memory_patch_radius > 8)
    throw ConfigError(owner + ": memory_patch_radius must be in [0, 8], got " +
                      std::to_string(config.memory_patch_radius));
  if (config.dead_end_lookahead < 0 || config.dead_end_lookahead > 8)
    throw ConfigError(owner + ": dead_end_lookahead must be in [0, 8], got " +
                      std::to_string(config.dead_end_lookahead));
  // The policy sees what grid_env gave it in training: the sensor's features,
  // then the memory patch.
  if (config.memory_patch_radius > 0)
    grid::appendVisitedPatchFeatures(spec.features, config.memory_patch_radius);
  const PolicyContext context{spec.features, actions, config.seed};
  configurePlugin(policy_name, policy_section, [&] { policy->configure(policy_section, context); });
  if (config.weights_path.empty()) throw ConfigError(owner + ": no weights path given");
  policy->load(config.weights_path);

  sensor_ = std::move(sensor);
  policy_ = std::move(policy);
  spec_ = std::move(spec);
  action_features_ = std::move(action_features);
  sensor_dim_ = sensor_dim;
  memory_radius_ = config.memory_patch_radius;
  visited_.clear();
  raw_.resize(spec_.features.dim());
  obs_.resize(spec_.features.dim());
}

void PolicyStepCore::resetMemory() {
  visited_.clear();
}

void PolicyStepCore::markVisited(GridCell cell) {
  if (memory_radius_ > 0) visited_.insert(grid::poseKey({cell.x, cell.y, 0}));
}

const WorldQuery& PolicyStepCore::worldQuery(const PolicyPlannerConfig& config,
                                             const ob::SpaceInformation& si,
                                             const std::string& owner) {
  if (config.world) return *config.world;
  if (!fcl_query_) {
    const auto checker =
        std::dynamic_pointer_cast<const FclValidityChecker>(si.getStateValidityChecker());
    if (!checker)
      throw std::invalid_argument(
          owner +
          ": no world for the sensor: set PolicyPlannerConfig::world or use an "
          "FclValidityChecker");
    // The checker owns a shared_ptr to the world; keep it alive with the adapter.
    query_checker_ = checker;
    fcl_query_ = std::make_shared<FclWorldQuery>(checker->world(), config.resolution);
  }
  return *fcl_query_;
}

GreedyStep PolicyStepCore::step(const PolicyPlannerConfig& config, const ob::SpaceInformation& si,
                                SpaceKind kind, const WorldQuery& world, const GridPose& pose,
                                const ob::State* current, const Eigen::Vector2d& goal_point,
                                Rng& rng, ob::State* next, GridPose* next_pose, int* action_out) {
  sensor_->measure(world, worldPose(config, pose), goal_point, raw_.head(sensor_dim_));
  if (memory_radius_ > 0) {
    markVisited(pose.cell());
    const auto visited = [this](int x, int y) {
      return visited_.count(grid::poseKey({x, y, 0})) != 0;
    };
    grid::writeVisitedPatch(pose, memory_radius_, visited, raw_.tail(raw_.size() - sensor_dim_));
  }
  normalizeInto(raw_, spec_.features, obs_);
  ActionMask mask = ActionMask::all(grid::kActions);
  if (config.sensor_rule_mask)
    for (int a = 0; a < grid::kActions; ++a)
      if (static_cast<int>(raw_(action_features_[static_cast<std::size_t>(a)])) == 1)
        mask.set(a, false);
  if (config.motion_validator_mask)
    for (int a = 0; a < grid::kActions; ++a) {
      if (!mask.allowed(a)) continue;
      poseToState(kind, worldPose(config, grid::kinematicStep(pose, a)), next);
      if (!si.checkMotion(current, next)) mask.set(a, false);
    }
  if (config.dead_end_lookahead > 0 && !mask.none()) {
    // The lookahead revisits poses along its branches; each lattice step is
    // checked once per call (the world may change between calls).
    step_free_.clear();
    ob::State* from = si.allocState();
    ob::State* to = si.allocState();
    const auto step_free = [&](const GridPose& p, int a) {
      const auto [it, inserted] = step_free_.try_emplace(grid::poseKey(p) * 3 + a, false);
      if (inserted) {
        poseToState(kind, worldPose(config, p), from);
        poseToState(kind, worldPose(config, grid::kinematicStep(p, a)), to);
        it->second = si.checkMotion(from, to);
      }
      return it->second;
    };
    const GridCell goal_cell = cellOf(config, goal_point.x(), goal_point.y());
    mask = mask & grid::deadEndFreeMask(pose, goal_cell, config.dead_end_lookahead, step_free);
    si.freeState(from);
    si.freeState(to);
  }
  if (mask.none()) return GreedyStep::MaskBlocked;
  const int action = policy_->act(obs_, mask, ActMode::Greedy, rng);
  if (action_out != nullptr) *action_out = action;
  *next_pose = grid::kinematicStep(pose, action);
  poseToState(kind, worldPose(config, *next_pose), next);
  return si.checkMotion(current, next) ? GreedyStep::Ok : GreedyStep::InvalidMotion;
}

}  // namespace qplan::bridge::detail
