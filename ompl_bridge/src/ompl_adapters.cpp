#include "qplan/bridge/ompl_adapters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "qplan/errors.hpp"

namespace qplan::bridge {

namespace ob = ompl::base;

namespace {

const ob::StateSpace& spaceOf(const ob::SpaceInformationPtr& si, const char* who) {
  if (!si) throw std::invalid_argument(std::string(who) + ": null SpaceInformation");
  return *si->getStateSpace();
}

std::shared_ptr<const FclWorld> requireWorld(std::shared_ptr<const FclWorld> world,
                                             const char* who) {
  if (!world) throw std::invalid_argument(std::string(who) + ": null FclWorld");
  return world;
}

// SO2's range is [-pi, pi).
double wrapYaw(double yaw) {
  double w = std::remainder(yaw, 2.0 * M_PI);
  if (w >= M_PI) w -= 2.0 * M_PI;
  return w;
}

}  // namespace

SpaceKind detectSpaceKind(const ob::StateSpace& space) {
  if (dynamic_cast<const ob::SE2StateSpace*>(&space) != nullptr) return SpaceKind::SE2;
  if (const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(&space)) {
    if (rv->getDimension() == 2) return SpaceKind::R2;
    throw std::invalid_argument("qplan::bridge: RealVectorStateSpace '" + space.getName() +
                                "' has dimension " + std::to_string(rv->getDimension()) +
                                ", expected 2");
  }
  throw std::invalid_argument("qplan::bridge: unsupported state space '" + space.getName() +
                              "' (expected SE2StateSpace or RealVectorStateSpace(2))");
}

Pose2D stateToPose(SpaceKind kind, const ob::State* state) {
  if (kind == SpaceKind::SE2) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return {s->getX(), s->getY(), s->getYaw()};
  }
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1], 0.0};
}

void poseToState(SpaceKind kind, const Pose2D& pose, ob::State* state) {
  if (kind == SpaceKind::SE2) {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(pose.x, pose.y);
    s->setYaw(wrapYaw(pose.yaw));
    return;
  }
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  v[0] = pose.x;
  v[1] = pose.y;
}

// ------------------------------------------------------ validity checker --

FclValidityChecker::FclValidityChecker(const ob::SpaceInformationPtr& si,
                                       std::shared_ptr<const FclWorld> world)
    : ob::StateValidityChecker(si),
      world_(requireWorld(std::move(world), "FclValidityChecker")),
      kind_(detectSpaceKind(spaceOf(si, "FclValidityChecker"))) {
  specs_.clearanceComputationType = world_->robot().kind == RobotShape::Kind::Box
                                        ? ob::StateValidityCheckerSpecs::APPROXIMATE
                                        : ob::StateValidityCheckerSpecs::EXACT;
  specs_.hasValidDirectionComputation = false;
}

bool FclValidityChecker::isValid(const ob::State* state) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  return world_->isValid(stateToPose(kind_, state));
}

double FclValidityChecker::clearance(const ob::State* state) const {
  return world_->clearance(stateToPose(kind_, state));
}

// ------------------------------------------------------ motion validator --

FclMotionValidator::FclMotionValidator(const ob::SpaceInformationPtr& si,
                                       std::shared_ptr<const FclWorld> world, double resolution)
    : ob::MotionValidator(si),
      world_(requireWorld(std::move(world), "FclMotionValidator")),
      kind_(detectSpaceKind(spaceOf(si, "FclMotionValidator"))),
      resolution_(resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw ConfigError(
        "FclMotionValidator: resolution (map units between motion samples): "
        "expected a finite value > 0, got " +
        std::to_string(resolution));
}

int FclMotionValidator::firstInvalidSample(const Pose2D& a, const Pose2D& b, int& n) const {
  const FclWorld::MotionSamples m = world_->sampleMotion(a, b, resolution_);
  checks_.fetch_add(static_cast<std::uint64_t>(m.checks), std::memory_order_relaxed);
  n = m.segments;
  return m.first_invalid;
}

bool FclMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  int n = 0;
  const bool ok = firstInvalidSample(stateToPose(kind_, s1), stateToPose(kind_, s2), n) < 0;
  (ok ? valid_ : invalid_)++;
  return ok;
}

bool FclMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                     std::pair<ob::State*, double>& lastValid) const {
  const Pose2D a = stateToPose(kind_, s1);
  const Pose2D b = stateToPose(kind_, s2);
  int n = 0;
  const int invalid = firstInvalidSample(a, b, n);
  if (invalid < 0) {
    ++valid_;
    return true;
  }
  ++invalid_;
  const int last = std::max(0, invalid - 1);
  const double t = static_cast<double>(last) / n;
  lastValid.second = t;
  if (lastValid.first != nullptr) {
    if (last == 0) {
      si_->copyState(lastValid.first, s1);
    } else {
      poseToState(kind_, FclWorld::motionSample(a, b, last, n), lastValid.first);
    }
  }
  return false;
}

// ------------------------------------------------------ space information --

namespace {

// The plane (x, y) as a projection. Debian's OMPL 1.5.2 with Eigen 3.4 aborts
// in RealVectorIdentityProjectionEvaluator::project (the default projection
// of a 2-D RealVector space, used by KPIECE1 and others): it resizes an
// Eigen::Ref. This one writes the coordinates without resizing.
class PlaneProjection : public ob::ProjectionEvaluator {
 public:
  explicit PlaneProjection(const ob::StateSpace* space) : ob::ProjectionEvaluator(space) {}
  unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    cellSizes_ = {(b.high[0] - b.low[0]) / 20.0, (b.high[1] - b.low[1]) / 20.0};
  }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    projection(0) = v[0];
    projection(1) = v[1];
  }
};

// RealVector(2) with PlaneProjection as its default projection (registered
// where OMPL registers its own, so the space's params stay consistent).
class PlaneStateSpace : public ob::RealVectorStateSpace {
 public:
  PlaneStateSpace() : ob::RealVectorStateSpace(2) {}
  void registerProjections() override {
    registerDefaultProjection(std::make_shared<PlaneProjection>(this));
  }
};

}  // namespace

ob::SpaceInformationPtr makeSpaceInformation(std::shared_ptr<const FclWorld> world, SpaceKind kind,
                                             double motion_resolution) {
  world = requireWorld(std::move(world), "makeSpaceInformation");
  if (!world->bounds()) throw std::invalid_argument("makeSpaceInformation: the world is unbounded");
  const Rect& r = *world->bounds();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, r.x0);
  bounds.setHigh(0, r.x1);
  bounds.setLow(1, r.y0);
  bounds.setHigh(1, r.y1);
  ob::StateSpacePtr space;
  if (kind == SpaceKind::SE2) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    se2->setBounds(bounds);
    space = se2;
  } else {
    auto r2 = std::make_shared<PlaneStateSpace>();
    r2->setBounds(bounds);
    space = r2;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FclValidityChecker>(si, world));
  si->setMotionValidator(std::make_shared<FclMotionValidator>(si, world, motion_resolution));
  si->setup();
  return si;
}

ob::SpaceInformationPtr makeSpaceInformation(const GridMap& map, const RobotShape& robot,
                                             SpaceKind kind) {
  auto world = std::make_shared<const FclWorld>(FclWorld::fromGrid(map, robot));
  return makeSpaceInformation(std::move(world), kind, defaultMotionResolution(map));
}

std::uint64_t collisionChecks(const ob::SpaceInformation& si) {
  std::uint64_t total = 0;
  if (const auto* c = dynamic_cast<const FclValidityChecker*>(si.getStateValidityChecker().get()))
    total += c->checks();
  if (const auto* m = dynamic_cast<const FclMotionValidator*>(si.getMotionValidator().get()))
    total += m->checks();
  return total;
}

void resetCollisionChecks(const ob::SpaceInformation& si) {
  if (auto* c = dynamic_cast<FclValidityChecker*>(si.getStateValidityChecker().get()))
    c->resetChecks();
  if (auto* m = dynamic_cast<FclMotionValidator*>(si.getMotionValidator().get())) m->resetChecks();
}

}  // namespace qplan::bridge
