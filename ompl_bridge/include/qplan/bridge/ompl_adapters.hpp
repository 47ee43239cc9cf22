#pragma once
// OMPL adapters over the FCL world (docs/ompl-bridge.md, "Collision checking"):
// a StateValidityChecker, a MotionValidator and a SpaceInformation factory,
// for SE2 (x, y, yaw) and RealVector(2) (x, y; yaw 0) state spaces.
//
// Both adapters detect the state space at construction and throw
// std::invalid_argument for any other space (or a RealVector space whose
// dimension is not 2). Their predicates never log and never throw.
//
// Collision checks are counted: one per FclWorld::isValid call, in an atomic
// counter (relaxed; several threads may check concurrently, as FclWorld
// allows). The counts let `qplan bench` report collision checks per query;
// collisionChecks(si) sums both adapters of a SpaceInformation.
#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "qplan/bridge/fcl_world.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"

namespace qplan::bridge {

/// The state spaces the adapters understand.
enum class SpaceKind {
  SE2,  ///< ompl::base::SE2StateSpace: (x, y, yaw)
  R2,   ///< ompl::base::RealVectorStateSpace of dimension 2: (x, y), yaw 0
};

/// The kind of `space`; throws std::invalid_argument for any other space.
SpaceKind detectSpaceKind(const ompl::base::StateSpace& space);

/// The pose a state of a space of kind `kind` stands for.
Pose2D stateToPose(SpaceKind kind, const ompl::base::State* state);
/// Writes `pose` into `state` (R2 ignores the yaw).
void poseToState(SpaceKind kind, const Pose2D& pose, ompl::base::State* state);

/// Default motion-check resolution as a fraction of the map's cell size:
/// 0.1 cells. With it a point robot's diagonal grid step (sqrt(2) cells, 15
/// segments) never samples the corner shared with the side cells (the
/// CornerCutting::Allow answer), and a circle robot of radius r in
/// (0.036, 0.5) cells answers CornerCutting::Forbid (fcl_world.hpp).
inline constexpr double kDefaultMotionResolutionCells = 0.1;
/// The goal region of a query between grid cells (qplan bench, qplan plan):
/// the goal cell's centre ± 0.49 cells, a disc inside the goal cell, so that
/// reaching it means standing in that cell (times map.resolution() in map
/// units; summary.json and path.json record it as goal_tolerance).
inline constexpr double kGoalToleranceCells = 0.49;
/// The largest robot radius of a grid task (qplan bench's robot_radius, qplan
/// plan's --robot-radius), in cells. Below half a cell a circle robot fits in
/// every free cell (maps::robotFreeCells keeps them all) and its grid steps
/// answer CornerCutting::Forbid, the rule of MovingAI's optimal lengths.
inline constexpr double kMaxRobotRadiusCells = 0.49;
/// The robot radius of a grid task when none is given, in cells.
inline constexpr double kDefaultRobotRadiusCells = 0.25;

/// kDefaultMotionResolutionCells * map.resolution(), in map units.
inline double defaultMotionResolution(const GridMap& map) {
  return kDefaultMotionResolutionCells * map.resolution();
}

/// State validity (and clearance) from an FclWorld.
class FclValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// Throws std::invalid_argument on an unsupported state space or a null
  /// world (or si).
  FclValidityChecker(const ompl::base::SpaceInformationPtr& si,
                     std::shared_ptr<const FclWorld> world);

  using ompl::base::StateValidityChecker::clearance;
  using ompl::base::StateValidityChecker::isValid;

  /// FclWorld::isValid of the state's pose (the world's bounds decide what is
  /// outside; the state space's bounds are not consulted). One check.
  bool isValid(const ompl::base::State* state) const override;
  /// FclWorld::clearance of the state's pose: 0 in collision; exact for point
  /// and circle robots, approximate for box robots (the specs say which). Not
  /// counted as a collision check.
  double clearance(const ompl::base::State* state) const override;

  SpaceKind kind() const { return kind_; }
  const FclWorld& world() const { return *world_; }
  /// Number of isValid calls since construction or resetChecks().
  std::uint64_t checks() const { return checks_.load(std::memory_order_relaxed); }
  void resetChecks() { checks_.store(0, std::memory_order_relaxed); }

 private:
  std::shared_ptr<const FclWorld> world_;
  SpaceKind kind_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

/// Discrete motion validity from an FclWorld.
///
/// A motion s1 -> s2 is checked at exactly the poses FclWorld::isMotionValid
/// samples (n + 1 poses at t = i / n, n = max(1, ceil(|p2 - p1| /
/// resolution)), yaw along the shorter arc, a pure rotation every
/// `resolution` radians), in order from s1, stopping at the first invalid
/// one, so the answer equals FclWorld::isMotionValid(pose(s1), pose(s2),
/// resolution). Unlike OMPL's DiscreteMotionValidator s1 is checked too, so
/// an invalid s1 gives an invalid motion. Each sampled pose is one counted
/// collision check: a valid motion costs n + 1 checks. The OMPL valid/invalid
/// motion counters are updated as OMPL documents (they are plain integers in
/// OMPL, not thread-safe; checks() is).
class FclMotionValidator : public ompl::base::MotionValidator {
 public:
  /// `resolution` is the largest distance between consecutive samples, in
  /// map units (e.g. defaultMotionResolution(map)). Throws ConfigError
  /// unless resolution > 0 and finite, std::invalid_argument on an
  /// unsupported state space or a null world (or si).
  FclMotionValidator(const ompl::base::SpaceInformationPtr& si,
                     std::shared_ptr<const FclWorld> world, double resolution);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// As above; on an invalid motion lastValid.first (when not null) receives
  /// the last valid sample before the first invalid one and lastValid.second
  /// its t in [0, 1): s1 itself (t = 0) when the first sample after s1 is
  /// invalid. When s1 itself is invalid, lastValid.first is a copy of s1 and t
  /// = 0 (OMPL assumes s1 valid). On a valid motion lastValid is untouched.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  double resolution() const { return resolution_; }
  SpaceKind kind() const { return kind_; }
  const FclWorld& world() const { return *world_; }
  /// Number of poses checked since construction or resetChecks().
  std::uint64_t checks() const { return checks_.load(std::memory_order_relaxed); }
  void resetChecks() { checks_.store(0, std::memory_order_relaxed); }

 private:
  // Index of the first invalid sample (0 = s1), or -1 when all are valid;
  // `n` receives the number of segments.
  int firstInvalidSample(const Pose2D& a, const Pose2D& b, int& n) const;

  std::shared_ptr<const FclWorld> world_;
  SpaceKind kind_;
  double resolution_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

/// A SpaceInformation over a new SE2 or R2 state space whose (x, y) bounds are
/// the world's bounds, with an FclValidityChecker and an FclMotionValidator at
/// `motion_resolution` (map units), already setup(). Throws
/// std::invalid_argument for a null or unbounded world, ConfigError for a bad
/// resolution.
/// SE2's yaw is SO2's [-pi, pi).
ompl::base::SpaceInformationPtr makeSpaceInformation(std::shared_ptr<const FclWorld> world,
                                                     SpaceKind kind, double motion_resolution);
/// The same for a grid map: FclWorld::fromGrid(map, robot) and
/// defaultMotionResolution(map).
ompl::base::SpaceInformationPtr makeSpaceInformation(const GridMap& map, const RobotShape& robot,
                                                     SpaceKind kind);

/// Total collision checks of si's FclValidityChecker and FclMotionValidator
/// (either may be absent or of another type; it then counts 0).
std::uint64_t collisionChecks(const ompl::base::SpaceInformation& si);
/// Resets both counters (where present).
void resetCollisionChecks(const ompl::base::SpaceInformation& si);

}  // namespace qplan::bridge
