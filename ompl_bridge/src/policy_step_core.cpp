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

namespace ob = ompl::base;

namespace qplan::bridge::detail {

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
  use(LoadedPolicy::load(config, owner));
}

void PolicyStepCore::use(std::shared_ptr<const LoadedPolicy> policy) {
  if (!policy) throw std::invalid_argument("PolicyStepCore: null LoadedPolicy");
  observation_ = policy->makeObservationModel();
  policy_ = std::move(policy);
}

const WorldQuery& PolicyStepCore::worldQuery(const PolicyPlannerConfig& config,
                                             const ob::SpaceInformation& si,
                                             const std::string& owner) {
  if (config.world) return *config.world;
  if (!fcl_query_) {
    const auto checker =
        std::dynamic_pointer_cast<const FclValidityChecker>(si.getStateValidityChecker());
    if (!checker)
      throw ConfigError(owner +
                        ": world: no world for the sensor: set PolicyPlannerConfig::world or "
                        "give the SpaceInformation an FclValidityChecker");
    // The checker owns a shared_ptr to the world; keep it alive with the adapter.
    query_checker_ = checker;
    fcl_query_ = std::make_shared<FclWorldQuery>(checker->world(), config.resolution);
  }
  return *fcl_query_;
}

GreedyStep PolicyStepCore::step(const PolicyPlannerConfig& config, const ob::SpaceInformation& si,
                                SpaceKind kind, const WorldQuery& world, const GridPose& pose,
                                const ob::State* current, const Eigen::Vector2d& goal_point,
                                Rng& rng, ob::State* next, GridPose* next_pose, int* action_out,
                                bool skip_dead_end, bool force_motion_validator_mask) {
  // One lattice step, decided by the motion validator. The lookahead
  // revisits poses along its branches; each step is checked once per call
  // (the world may change between calls).
  // The two scratch states are allocated on the first check only: without
  // motion_valid, dead_end or the motion-validator mask there is none.
  step_free_.clear();
  ob::State* from = nullptr;
  ob::State* to = nullptr;
  const auto step_free = [&](const GridPose& p, int a) {
    const auto [it, inserted] =
        step_free_.try_emplace(grid::poseKey(p) * grid::kMaxGridActions + a, false);
    if (inserted) {
      if (from == nullptr) {
        from = si.allocState();
        to = si.allocState();
      }
      poseToState(kind, worldPose(config, p), from);
      poseToState(kind, worldPose(config, grid::kinematicStep(p, a)), to);
      it->second = si.checkMotion(from, to);
    }
    return it->second;
  };
  const GridCell goal_cell = cellOf(config, goal_point.x(), goal_point.y());
  observation_.observe(world, pose, worldPose(config, pose), goal_point, goal_cell, step_free,
                       !skip_dead_end);
  ActionMask mask = observation_.mask();
  if (config.motion_validator_mask || force_motion_validator_mask)
    for (int a = 0; a < observation_.actionCount(); ++a)
      if (mask.allowed(a) && !step_free(pose, a)) mask.set(a, false);
  if (from != nullptr) {
    si.freeState(from);
    si.freeState(to);
  }
  if (mask.none()) return GreedyStep::MaskBlocked;
  const int action = policy_->act(observation_.observation(), mask, rng);
  if (action_out != nullptr) *action_out = action;
  *next_pose = grid::kinematicStep(pose, action);
  poseToState(kind, worldPose(config, *next_pose), next);
  return si.checkMotion(current, next) ? GreedyStep::Ok : GreedyStep::InvalidMotion;
}

}  // namespace qplan::bridge::detail
