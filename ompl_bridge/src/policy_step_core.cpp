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
  return {centre.x(), centre.y(), grid::headingYaw(p.heading)};
}

PolicyStepCore::PolicyStepCore() = default;
PolicyStepCore::~PolicyStepCore() {
  freeScratch();
}

void PolicyStepCore::freeScratch() {
  if (scratch_space_) {
    scratch_space_->freeState(from_);
    scratch_space_->freeState(to_);
  }
  scratch_space_.reset();
  from_ = to_ = nullptr;
}

void PolicyStepCore::load(const PolicyPlannerConfig& config, const std::string& owner) {
  use(LoadedPolicy::load(config, owner));
}

void PolicyStepCore::use(std::shared_ptr<const LoadedPolicy> policy) {
  if (!policy) throw std::invalid_argument("PolicyStepCore: null LoadedPolicy");
  observation_ = policy->makeObservationModel();
  policy_ = std::move(policy);
  beginQuery();
}

void PolicyStepCore::beginQuery() {
  step_memo_.clear();
  lookahead_.clear();
  lookahead_goal_.reset();
}

const WorldQuery& PolicyStepCore::worldQuery(const PolicyPlannerConfig& config,
                                             const ob::SpaceInformation& si, const char* owner) {
  if (config.world) return *config.world;
  if (!fcl_query_) {
    const auto checker =
        std::dynamic_pointer_cast<const FclValidityChecker>(si.getStateValidityChecker());
    if (!checker)
      throw ConfigError(std::string(owner) +
                        ": world: no world for the sensor: set PolicyPlannerConfig::world or "
                        "give the SpaceInformation an FclValidityChecker");
    // The checker owns a shared_ptr to the world; keep it alive with the adapter.
    query_checker_ = checker;
    fcl_query_ = std::make_shared<FclWorldQuery>(checker->world(), config.resolution);
  }
  return *fcl_query_;
}

void PolicyStepCore::resolveLattice(const PolicyPlannerConfig& config,
                                    const ob::SpaceInformation& si) {
  const ob::MotionValidatorPtr& validator = si.getMotionValidator();
  if (validator == resolved_validator_ && config.resolution == resolved_resolution_ &&
      config.origin == resolved_origin_)
    return;
  resolved_validator_ = validator;
  resolved_resolution_ = config.resolution;
  resolved_origin_ = config.origin;
  grid_ = nullptr;
  beginQuery();  // memoised answers were another validator's
  if (scratch_space_ != si.getStateSpace()) freeScratch();
  const auto* fcl = dynamic_cast<const FclMotionValidator*>(validator.get());
  if (fcl == nullptr) return;
  const GridMap* map = fcl->world().sourceGrid();
  const auto rule = fcl->world().latticeStepRule(fcl->resolution());
  // The lattice the policy steps on must be the grid's own.
  if (map == nullptr || !rule || map->resolution() != config.resolution ||
      map->origin() != config.origin)
    return;
  grid_ = map;
  grid_rule_ = *rule;
}

bool PolicyStepCore::gridStepFree(const GridPose& from, const GridPose& to) const {
  // Any lattice neighbour or the same cell (a turn in place), whatever the
  // headings: a point or circle robot's motion does not depend on them.
  if (grid_->occupied(from.x, from.y) || grid_->occupied(to.x, to.y)) return false;
  const int dx = to.x - from.x, dy = to.y - from.y;
  if (dx != 0 && dy != 0 && grid_rule_ == CornerCutting::Forbid &&
      (grid_->occupied(from.x + dx, from.y) || grid_->occupied(from.x, from.y + dy)))
    return false;
  return true;
}

bool PolicyStepCore::latticeStepFree(const PolicyPlannerConfig& config,
                                     const ob::SpaceInformation& si, SpaceKind kind,
                                     const GridPose& p, int action) {
  if (grid_ != nullptr) return gridStepFree(p, grid::kinematicStep(p, action));
  // Motion validator: one answer per pose and action for the whole query
  // (bit a: known, bit 8 + a: free).
  auto [entry, inserted] = step_memo_.tryEmplace(grid::poseKey(p), 0);
  const std::int64_t known = std::int64_t{1} << action, free = std::int64_t{1} << (8 + action);
  if ((*entry & known) == 0) {
    if (from_ == nullptr) {
      scratch_space_ = si.getStateSpace();
      from_ = scratch_space_->allocState();
      to_ = scratch_space_->allocState();
    }
    poseToState(kind, worldPose(config, p), from_);
    poseToState(kind, worldPose(config, grid::kinematicStep(p, action)), to_);
    *entry |= known | (si.checkMotion(from_, to_) ? free : 0);
  }
  return (*entry & free) != 0;
}

bool PolicyStepCore::checkMotion(const PolicyPlannerConfig& config, const ob::SpaceInformation& si,
                                 SpaceKind kind, const GridPose& from, const ob::State* from_state,
                                 const GridPose& to, const ob::State* to_state) {
  resolveLattice(config, si);
  if (grid_ != nullptr && std::abs(to.x - from.x) <= 1 && std::abs(to.y - from.y) <= 1 &&
      isLatticeState(config, kind, from, from_state) && isLatticeState(config, kind, to, to_state))
    return gridStepFree(from, to);
  return si.checkMotion(from_state, to_state);
}

bool PolicyStepCore::isLatticeState(const PolicyPlannerConfig& config, SpaceKind kind,
                                    const GridPose& pose, const ob::State* state) {
  const Pose2D lattice = worldPose(config, pose);
  const Pose2D actual = stateToPose(kind, state);
  // SE2 keeps yaw in [-pi, pi) (poseToState wraps it), the lattice's heading
  // h is h * pi / 4 in [0, 2 pi): equal when they differ by a whole turn
  // (std::remainder is exact, and so is the difference of a wrapped angle and
  // its original).
  return actual.x == lattice.x && actual.y == lattice.y &&
         (kind == SpaceKind::R2 || std::remainder(actual.yaw - lattice.yaw, 2.0 * M_PI) == 0.0);
}

GreedyStep PolicyStepCore::step(const PolicyPlannerConfig& config, const ob::SpaceInformation& si,
                                SpaceKind kind, const WorldQuery& world, const GridPose& pose,
                                const ob::State* current, const Eigen::Vector2d& goal_point,
                                Rng& rng, ob::State* next, GridPose* next_pose, int* action_out,
                                bool skip_dead_end, bool force_motion_validator_mask) {
  resolveLattice(config, si);
  const auto step_free = [&](const GridPose& p, int a) {
    return latticeStepFree(config, si, kind, p, a);
  };
  const GridCell goal_cell = cellOf(config, goal_point.x(), goal_point.y());
  if (lookahead_goal_ != goal_cell) {  // lookahead results hold for one goal
    lookahead_.clear();
    lookahead_goal_ = goal_cell;
  }
  observation_.observe(world, pose, worldPose(config, pose), goal_point, goal_cell, step_free,
                       !skip_dead_end, &lookahead_);
  ActionMask mask = observation_.mask();
  if (config.motion_validator_mask || force_motion_validator_mask)
    grid::maskBlockedSteps(mask, pose, observation_.actionCount(), step_free);
  if (mask.none()) return GreedyStep::MaskBlocked;
  const int action = policy_->act(observation_.observation(), mask, rng);
  if (action_out != nullptr) *action_out = action;
  *next_pose = grid::kinematicStep(pose, action);
  poseToState(kind, worldPose(config, *next_pose), next);
  return checkMotion(config, si, kind, pose, current, *next_pose, next) ? GreedyStep::Ok
                                                                        : GreedyStep::InvalidMotion;
}

}  // namespace qplan::bridge::detail
