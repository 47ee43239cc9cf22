#pragma once
// The crowd world as an optional side interface of an Environment. Core's
// Environment knows nothing of crowds; crowd_env also derives from
// CrowdWorldSource, and crowd-aware code finds it with crowdWorldOf(env), a
// dynamic_cast: the classical robot policies (orca_robot, dwa_robot, ...),
// the episode dumps and `qplan render`. Sensors reach the same state through
// CrowdWorldQuery, the WorldQuery crowd_env hands them.
//
// Cross-.so contract as for qplan/grid/grid_episode.hpp: the key functions
// (the destructors) are defined in libqplan_crowd.so, so a plugin using these
// types must link qplan::crowd (shared), never a copy.
//
// Units and frames: metres, seconds, radians; the world frame of
// qplan/types.hpp. Not thread safe, like the environment.
#include <string>
#include <vector>

#include "qplan/crowd/crowd.hpp"
#include "qplan/environment.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/policy.hpp"
#include "qplan/world.hpp"

namespace qplan::crowd {

enum class Kinematics { Holonomic, Unicycle };
/// "holonomic", "unicycle".
const char* toString(Kinematics kinematics);

/// One discrete robot action. Holonomic: move at `speed` in the world-frame
/// direction `angle`. Unicycle: turn by `angle` (relative, within the
/// robot's max_rotation), then move at `speed` along the new heading.
struct RobotCommand {
  double speed = 0.0;
  double angle = 0.0;
};

/// The robot's fixed attributes.
struct RobotModel {
  double radius = 0.3;
  double preferred_speed = 1.0;  // also its largest speed
  Kinematics kinematics = Kinematics::Holonomic;
  double max_rotation = 0.0;  // unicycle: largest heading change per step, radians
};

/// The robot's pose and velocity after a command held for dt from `pose`: a
/// straight segment. Holonomic: the heading turns to the direction of motion
/// (kept when the speed is 0). The one implementation of the robot's motion,
/// used by crowd_env and by every policy that predicts it.
struct RobotMotion {
  Pose2D pose;
  Vec2 velocity{0.0, 0.0};
};
RobotMotion applyCommand(const RobotModel& robot, const Pose2D& pose, const RobotCommand& command,
                         double dt);

/// The index of the action in `allowed` whose velocity (applyCommand from
/// `pose`) is nearest to `velocity`, the first one on a tie; -1 when
/// `allowed` has none. How the classical robot policies turn a model's
/// continuous velocity into one of the environment's actions.
int nearestAction(const RobotModel& robot, const Pose2D& pose,
                  const std::vector<RobotCommand>& actions, const ActionMask& allowed,
                  const Vec2& velocity, double dt);

enum class CollisionWith { Nothing, Human, Wall };

/// A human replaced by a new arrival after a step (crowd_env's
/// humans.respawn_on_arrival): row `row` of human_positions holds the new
/// human's start, and `before` where the old one ended that step, so that
/// the step's motion runs from row - 1 to `before`, not to the new start.
struct HumanRespawn {
  int row = 0;
  int human = 0;
  Vec2 before{0.0, 0.0};
};

/// Record of the current episode, for dumps, verifiers and pictures.
struct CrowdEpisode {
  std::string scenario;
  double dt = 0.25;
  double time_limit = 25.0;
  double goal_tolerance = 0.3;
  double discomfort_distance = 0.2;
  RobotModel robot;
  Vec2 goal{0.0, 0.0};
  std::vector<Box> walls;
  std::vector<double> human_radii;
  std::vector<MotionModel> human_models;
  std::vector<Pose2D> robot_poses;           // steps + 1, the start first
  std::vector<Vec2> robot_velocities;        // steps
  std::vector<Vec2> human_positions;         // (steps + 1) rows of human_radii.size()
  std::vector<HumanRespawn> human_respawns;  // ascending rows
  Outcome outcome = Outcome::Running;
  CollisionWith collision = CollisionWith::Nothing;
  int collision_index = -1;  // the human or wall hit
};

/// One step as the robot would predict it: see CrowdWorldSource::predictStep.
struct PredictedStep {
  double reward = 0.0;
  /// Success, Collision, Truncated (the time limit) or Running.
  Outcome outcome = Outcome::Running;
  /// As step()'s StepResult would say: the episode ends (success or
  /// collision), or is cut off by the time limit.
  bool terminated = false;
  bool truncated = false;
};

/// The live state of the crowd world: what a classical robot policy plans
/// from. Valid after reset(); references stay valid for the environment's
/// lifetime, their contents change with every reset() and step().
class CrowdWorldSource {
 public:
  virtual ~CrowdWorldSource();
  /// All agents: the robot at robotIndex() (controlled = false), then the
  /// humans. The robot's agent entry carries its position, velocity, goal,
  /// radius, preferred speed and visibility to the humans.
  virtual const Crowd& crowd() const = 0;
  virtual int robotIndex() const = 0;
  virtual const Pose2D& robotPose() const = 0;
  virtual const RobotModel& robotModel() const = 0;
  /// The action set, in action order.
  virtual const std::vector<RobotCommand>& actions() const = 0;
  virtual double dt() const = 0;
  virtual const CrowdEpisode& crowdEpisode() const = 0;
  /// CADRL's and SARL's one-step look-ahead: the step `action` would make if
  /// every human moved on at its current velocity for dt (no model, no goal
  /// changes). The robot moves by applyCommand; collisions, reward and
  /// outcome are step()'s own test over every human (also those the sensor
  /// does not report: out of its range, or beyond its slots), and
  /// `observation` receives what the environment's sensor would read after
  /// it, normalised as step()'s observation, with the frames before. Changes
  /// nothing of the episode, counts no clipped readings. Throws
  /// std::logic_error without a running episode, std::out_of_range for an
  /// action outside [0, actions().size()), std::invalid_argument when
  /// `observation` does not have observationSpace().dim() values. Does not
  /// allocate once the first call has sized its scratch. Not thread safe.
  virtual PredictedStep predictStep(int action, Eigen::Ref<Eigen::VectorXd> observation) const = 0;
};

inline const CrowdWorldSource* crowdWorldOf(const Environment& env) {
  return dynamic_cast<const CrowdWorldSource*>(&env);
}

/// The crowd world of `context`, for a policy named `policy` that reads it
/// (PolicySpecs::reads_environment); throws ConfigError naming `params` when
/// the context has no environment or one that is not a crowd world.
inline const CrowdWorldSource& requireCrowdWorld(const Params& params, const PolicyContext& context,
                                                 const std::string& policy) {
  const CrowdWorldSource* world =
      context.environment ? crowdWorldOf(*context.environment) : nullptr;
  if (!world)
    throw ConfigError(params.location() + ": " + params.path() + ": policy '" + policy +
                      "' plans from a crowd world's state and needs an environment that "
                      "provides one (crowd_env); " +
                      (context.environment ? "this environment does not" : "none was given to it"));
  return *world;
}

/// The WorldQuery a crowd world hands its sensor: occupiedAt() is true in the
/// static walls only (crowd_env's map frame is one of them); the agents are
/// reached here, so that a crowd sensor on any other world sees no one.
/// Safe for concurrent const calls, as WorldQuery requires.
class CrowdWorldQuery : public WorldQuery {
 public:
  ~CrowdWorldQuery() override;
  /// The humans as the robot senses them now (the robot itself excluded).
  virtual const std::vector<Agent>& humans() const = 0;
  /// Human positions `lag` steps ago (0 = now), clamped to the episode's
  /// start and to 15 steps; for sensors that stack frames.
  virtual const std::vector<Vec2>& humanPositionsAgo(int lag) const = 0;
  /// The robot's pose `lag` steps ago, clamped like humanPositionsAgo.
  virtual const Pose2D& robotPoseAgo(int lag) const = 0;
  /// The robot's velocity held over the last step (zero at the start).
  virtual const Vec2& robotVelocity() const = 0;
  virtual const std::vector<Box>& walls() const = 0;
  /// Distance along the unit `direction` from `origin` to the first wall, or
  /// `range` when none is within it (exact, unlike sampling occupiedAt).
  virtual double wallRayDistance(const Vec2& origin, const Vec2& direction, double range) const = 0;
};

inline const CrowdWorldQuery* crowdQueryOf(const WorldQuery& world) {
  return dynamic_cast<const CrowdWorldQuery*>(&world);
}

}  // namespace qplan::crowd
