#include "sector_sensor.hpp"

#include <cmath>

namespace qplan::plugins {

void SectorSensor::configure(Params& params) {
  const int range = static_cast<int>(params.getIntIn("range", 1, 16, 3));
  sampler_ = grid::SectorSampler(range);
  goal_distance_max_ = params.getDoubleIn("goal_distance_max", 1e-6, 1e9, 30.0);
  step_ = params.getDoubleIn("step", 0.0, 1e9, 0.0);

  spec_ = SensorSpec{};
  spec_.features.names = {"d_left", "d_front", "d_right", "goal_distance", "goal_bearing"};
  spec_.features.low = Eigen::VectorXd::Zero(5);
  spec_.features.low(4) = -M_PI;
  spec_.features.high.resize(5);
  spec_.features.high << range, range, range, goal_distance_max_, M_PI;
  spec_.roles[feature_role::kObstacleDistance] = {0, 1, 2};
  spec_.obstacle_range = range;
  spec_.roles[feature_role::kBlockedAction] = {0, 1, 2};
  spec_.roles[feature_role::kGoalDistance] = {3};
  spec_.roles[feature_role::kGoalBearing] = {4};  // a1 <-> left, a2 <-> front, a3 <-> right
}

void SectorSensor::measure(const WorldQuery& world, const Pose2D& pose, const Eigen::Vector2d& goal,
                           Eigen::Ref<Eigen::VectorXd> out) const {
  const double step = step_ > 0.0 ? step_ : world.resolution();
  const Eigen::Vector2d position(pose.x, pose.y);
  const auto d = sampler_.readings(world, position, pose.yaw, step);
  const Eigen::Vector2d to_goal = goal - position;
  out(0) = d[0];
  out(1) = d[1];
  out(2) = d[2];
  out(3) = to_goal.norm() / step;
  out(4) =
      to_goal.squaredNorm() > 0.0 ? grid::relativeBearing(pose.yaw, to_goal.x(), to_goal.y()) : 0.0;
}

}  // namespace qplan::plugins
