#pragma once
// point_world: a continuous 2-D world that is not a grid (plugins/point_world/README.md).
// A point robot in the square [0, size]² with disc obstacles drives with three
// actions: turn `turn_deg` left and move `step`, move `step` straight on, turn
// right and move. It exists to show that core, the runtime and the sensors
// need no grid types: it has its own WorldQuery (DiscWorld) that sector3
// measures through, and reports path metrics through episodeMetrics().
//
// Frames and units: the world frame of qplan/types.hpp (x right, y up, yaw in
// radians CCW from +x); lengths in map units. Defaults: README.md here.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/world.hpp"

namespace qplan::plugins {

struct Disc {
  Eigen::Vector2d centre{0.0, 0.0};
  double radius = 0.0;
};

/// WorldQuery of one task: a point is occupied when it lies in a disc
/// (distance to the centre <= radius) or outside [0, size]². Immutable after
/// construction, so concurrent queries are safe.
class DiscWorld final : public WorldQuery {
 public:
  DiscWorld() = default;
  /// Precondition: size > 0, resolution > 0.
  DiscWorld(double size, std::vector<Disc> discs, double resolution);
  bool occupiedAt(const Eigen::Vector2d& point) const override;
  /// The step length: the spacing of the sensor's samples.
  double resolution() const override { return resolution_; }
  /// True when the segment a -> b touches a disc or leaves the square (the
  /// square is convex: the endpoints decide). occupiedAt(b) implies true.
  bool segmentHits(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  double size() const { return size_; }
  const std::vector<Disc>& discs() const { return discs_; }

 private:
  double size_ = 1.0;
  std::vector<Disc> discs_;
  double resolution_ = 1.0;
};

struct PointWorldConfig {
  double size = 12.0;       // side of the square
  int obstacles = 2;        // discs per task
  double radius_min = 0.5;  // disc radii, uniform in [min, max]
  double radius_max = 1.5;
  double clearance = 2.0;                // free gap between discs and to the walls
  double step = 1.0;                     // move length per action
  double turn_deg = 45.0;                // heading change of the turning actions
  double goal_radius = 1.0;              // success: within this distance of the goal
  double min_start_goal_distance = 4.0;  // > goal_radius
  int max_steps = 48;                    // truncation
  double r_target = 10.0;                // reward on success
  double r_collision = -10.0;            // reward on a collision
  double progress = 1.0;                 // reward per step length of approach to the goal
  double step_cost = 0.05;               // subtracted from every ordinary step
};

struct PointTask {
  DiscWorld world;
  Pose2D start;  // yaw points at the goal
  Eigen::Vector2d goal{0.0, 0.0};
};

/// The task of `seed`: a pure function of (config, seed). Discs keep
/// `clearance` from each other and from the walls; start and goal lie at
/// least one step away from every disc and wall. Solvability under the
/// turning constraint is not checked (with the clearance it almost always
/// holds). Throws Error when the config leaves no room for a task.
PointTask generatePointTask(const PointWorldConfig& config, std::uint64_t seed);

/// The environment. Not thread safe (one instance per thread); the sensor is
/// owned (PluginPtr) and measures through the task's DiscWorld.
class PointWorld final : public Environment {
 public:
  static constexpr int kActions = 3;  // 0 = turn left, 1 = straight on, 2 = turn right
  PointWorld() = default;
  void configure(Params& params, PluginPtr<Sensor> sensor) override;
  BoxSpace observationSpace() const override { return spec_.features; }
  DiscreteSpace actionSpace() const override {
    return {kActions, {"turn_left", "forward", "turn_right"}};
  }
  /// detect_deadlock is ignored: capabilities().supports_deadlock is false.
  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override;
  /// Every action is always legal (the mask is all ones); one that collides
  /// ends the episode with Outcome::Collision without moving the robot.
  StepResult step(int action) override;
  /// path_length: step * moves made; optimal_length: the straight-line
  /// distance from the start to the goal disc, max(0, |goal - start| -
  /// goal_radius), a lower bound that ignores discs and turns (exact when
  /// nothing is in the way, as the start faces the goal); optimal_steps:
  /// ceil(optimal_length / step), the matching lower bound.
  EpisodeMetrics episodeMetrics(bool with_optimum) const override;
  const ClippedReadings* clippedReadings() const override { return &clipped_; }

  const PointTask& task() const { return task_; }
  const Pose2D& pose() const { return pose_; }

 private:
  void sense();

  PluginPtr<Sensor> sensor_;
  SensorSpec spec_;
  PointWorldConfig config_;
  PointTask task_;
  Pose2D pose_;
  int steps_ = 0;
  int moves_ = 0;
  bool running_ = false;
  Eigen::VectorXd raw_;
  Eigen::VectorXd obs_;
  ClippedReadings clipped_;
};

}  // namespace qplan::plugins
