#include "range_sensor.hpp"

#include <cmath>

namespace range_sensor {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// An angle wrapped into (-pi, pi].
double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

qplan::SensorSpec makeRangeSensorSpec(int range, double goal_distance_max) {
  qplan::SensorSpec spec;
  spec.features.names = {"ray_0",    "ray_p45", "ray_p90", "ray_p135",      "ray_180",
                         "ray_m135", "ray_m90", "ray_m45", "goal_distance", "goal_bearing"};
  spec.features.low = Eigen::VectorXd::Zero(kFeatureCount);
  spec.features.high = Eigen::VectorXd::Constant(kFeatureCount, range);
  spec.features.low(kGoalBearing) = -kPi;
  spec.features.high(kGoalBearing) = kPi;
  spec.features.high(kGoalDistance) = goal_distance_max;
  // What each feature means is declared by role (qplan/sensor.hpp), so the
  // layout is this sensor's own: grid_env finds the goal distance and the
  // obstacle distances by name.
  spec.roles[qplan::feature_role::kGoalDistance] = {kGoalDistance};
  spec.roles[qplan::feature_role::kGoalBearing] = {kGoalBearing};
  // Every ray is an obstacle distance for grid_env's reward (0 = nothing in range).
  for (int i = 0; i < kFeatureCount; ++i)
    if (kRayOfFeature[static_cast<std::size_t>(i)] != kNotARay)
      spec.roles[qplan::feature_role::kObstacleDistance].push_back(i);
  spec.obstacle_range = range;
  // a1 (turn left, step) <-> the +45° ray, a2 (forward) <-> 0°, a3 (right) <-> -45°:
  // on a grid, a reading of 1 step means that action's target cell is occupied.
  spec.roles[qplan::feature_role::kBlockedAction] = {1, 0, 7};
  return spec;
}

void RangeSensor::configure(qplan::Params& params) {
  range_ = static_cast<int>(params.getIntIn("range", 1, 64, 5));
  const double goal_distance_max = params.getDoubleIn("goal_distance_max", 1e-6, 1e9, 30.0);
  spec_ = makeRangeSensorSpec(range_, goal_distance_max);
}

int RangeSensor::castRay(const qplan::WorldQuery& world, const Eigen::Vector2d& origin,
                         double angle, double step, int range) {
  const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
  for (int k = 1; k <= range; ++k)
    if (world.occupiedAt(origin + (k * step) * direction)) return k;
  return 0;
}

void RangeSensor::measure(const qplan::WorldQuery& world, const qplan::Pose2D& pose,
                          const Eigen::Vector2d& goal, Eigen::Ref<Eigen::VectorXd> out) const {
  const double step = world.resolution();
  const Eigen::Vector2d position(pose.x, pose.y);
  for (int i = 0; i < kFeatureCount; ++i) {
    const int ray = kRayOfFeature[static_cast<std::size_t>(i)];
    if (ray == kNotARay) continue;
    out(i) = castRay(world, position, pose.yaw + ray * kPi / 4.0, step, range_);
  }
  const Eigen::Vector2d to_goal = goal - position;
  out(kGoalDistance) = to_goal.norm() / step;
  out(kGoalBearing) = to_goal.squaredNorm() > 0.0
                          ? wrapAngle(std::atan2(to_goal.y(), to_goal.x()) - pose.yaw)
                          : 0.0;
}

}  // namespace range_sensor
