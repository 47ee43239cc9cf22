#pragma once
// crowd_env: a continuous 2-D world with moving people (plugins/crowd_env/README.md).
// A disc robot drives among humans stepped by libs/crowd's motion models, on
// an open floor or among static walls (boxes, or the occupied cells of any map
// qplan loads). Episodes end in success (within goal_tolerance of the goal),
// collision (with a human or a wall, told apart in the episode record) or a
// time limit. Besides Environment it implements crowd::CrowdWorldSource, which
// the classical robot policies and the dumps read.
//
// Frames and units: the world frame of qplan/types.hpp; metres, seconds.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qplan/crowd/crowd_world.hpp"
#include "qplan/crowd/wall_index.hpp"
#include "qplan/environment.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {

enum class CrowdScenario { CircleCrossing, SquareCrossing, MapCrossing };
enum class RobotPlacement { Antipodal, Uniform };
enum class StartNoise { Centred, Positive };

struct HumanSpec {
  int count = 5;
  std::vector<crowd::MotionModel> models{crowd::MotionModel::Orca};  // cycled over the humans
  double radius_min = 0.3, radius_max = 0.3;
  double speed_min = 1.0, speed_max = 1.0;
  bool goal_change_on_arrival = false;  // CrowdNav++ end_goal_changing
  double goal_change_period = 0.0;      // s; 0: never (CrowdNav++: 5)
  double goal_change_chance = 0.0;      // per human and period
  double speed_cap = 0.0;        // m/s; > 0 caps every human's speed (CrowdNav++'s ORCA humans: 1)
  bool max_speed_drawn = false;  // avoid at up to the drawn speed, above speed_cap
  StartNoise start_noise = StartNoise::Centred;  // circle_crossing starts
  bool respawn_on_arrival = false;  // CrowdNav++ holonomic end_goal_changing: a new human
};

struct CrowdEnvConfig {
  CrowdScenario scenario = CrowdScenario::CircleCrossing;
  double circle_radius = 4.0;
  double square_width = 10.0;
  RobotPlacement robot_placement = RobotPlacement::Antipodal;
  double min_start_goal_distance = 6.0;     // Uniform placement only
  double robot_placement_half_width = 0.0;  // m; Uniform: > 0 draws in [-w, w]^2, 0 the arena
  HumanSpec humans;
  crowd::RobotModel robot;
  bool robot_visible = false;
  double goal_tolerance = 0.3;
  double dt = 0.25;
  double time_limit = 25.0;
  int speed_samples = 5;
  int heading_samples = 16;  // CrowdNav's 1 + 5 x 16 = 81 actions
  double discomfort_distance = 0.2;
  // Reward (CrowdNav's by default).
  double reward_success = 1.0;
  double reward_collision = -0.25;
  double discomfort_penalty_factor = 0.5;
  double reward_progress = 0.0;  // per metre of approach to the goal
  double reward_timeout = 0.0;
  crowd::OrcaParams orca;
  crowd::SocialForceParams social_force;
  // Static walls: boxes in world coordinates and/or a map's occupied cells.
  std::vector<crowd::Box> walls;
  std::string map_path;
};

class CrowdEnv final : public Environment, public crowd::CrowdWorldSource {
 public:
  CrowdEnv();
  ~CrowdEnv() override;
  void configure(Params& params, PluginPtr<Sensor> sensor) override;
  BoxSpace observationSpace() const override;
  DiscreteSpace actionSpace() const override;
  /// The task of `seed` is a pure function of (config, seed).
  /// detect_deadlock is ignored (supports_deadlock is false).
  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override;
  /// Every action is always legal. Humans choose their velocities from the
  /// state at the start of the step, then robot and humans move along straight
  /// segments; a collision is any overlap during the step (closest approach).
  StepResult step(int action) override;
  /// path_length, optimal_length (the straight line minus goal_tolerance, a
  /// lower bound) and the named crowd metrics of README.md.
  EpisodeMetrics episodeMetrics(bool with_optimum) const override;
  const ClippedReadings* clippedReadings() const override;

  // crowd::CrowdWorldSource
  const crowd::Crowd& crowd() const override;
  int robotIndex() const override { return 0; }
  const Pose2D& robotPose() const override;
  const crowd::RobotModel& robotModel() const override;
  const std::vector<crowd::RobotCommand>& actions() const override;
  double dt() const override;
  const crowd::CrowdEpisode& crowdEpisode() const override;
  crowd::PredictedStep predictStep(int action,
                                   Eigen::Ref<Eigen::VectorXd> observation) const override;

  struct State;  // crowd_env.cpp

 private:
  std::unique_ptr<State> s_;
};

/// The action set: `stop` first, then speed_samples exponentially spaced
/// speeds (CrowdNav's (e^{(i+1)/n} - 1) / (e - 1) * v_pref) for each of
/// heading_samples directions: world-frame angles 0, 2pi/h, ... when
/// holonomic, relative turns evenly from -max_rotation to max_rotation when
/// unicycle.
std::vector<crowd::RobotCommand> crowdActionSet(const CrowdEnvConfig& config);

}  // namespace qplan::plugins
