// A valid sensor whose readings leave their declared bounds on ordinary grid
// tasks: feature 3 ("goal_distance") is not clamped to its bound
// `goal_range` (default 4 cells), and feature 2 ("heading_cos", cos(yaw)
// rounded to 1e-12) has the bounds [0, 1], so it reads below them facing
// west-ish. Normalisation clips both; train, eval and plan warn once per
// feature and count them (tests/plugin/test_cli_clipping.cpp).
#include <cmath>

#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"

namespace qplan_test {

class OverrangeSensor final : public qplan::Sensor {
 public:
  void configure(qplan::Params& params) override {
    goal_range_ = params.getDoubleIn("goal_range", 1.0, 1e6, 4.0);
  }
  qplan::SensorSpec spec() const override {
    qplan::SensorSpec s;
    s.features.low = Eigen::Vector4d(0.0, -M_PI, 0.0, 0.0);
    s.features.high = Eigen::Vector4d(kRange, M_PI, 1.0, goal_range_);
    s.features.names = {"obstacle_ahead", "goal_bearing", "heading_cos", "goal_distance"};
    s.roles[qplan::feature_role::kObstacleDistance] = {0};
    s.roles[qplan::feature_role::kGoalBearing] = {1};
    s.roles[qplan::feature_role::kGoalDistance] = {3};
    s.obstacle_range = kRange;
    return s;
  }
  void measure(const qplan::WorldQuery& world, const qplan::Pose2D& pose,
               const Eigen::Vector2d& goal, Eigen::Ref<Eigen::VectorXd> out) const override {
    const Eigen::Vector2d position(pose.x, pose.y);
    const Eigen::Vector2d step(std::round(std::cos(pose.yaw)), std::round(std::sin(pose.yaw)));
    out(0) = 0.0;
    for (int k = 1; k <= static_cast<int>(kRange); ++k)
      if (world.occupiedAt(position + k * world.resolution() * step)) {
        out(0) = k;
        break;
      }
    const Eigen::Vector2d to_goal = goal - position;
    out(1) = to_goal.norm() > 0.0
                 ? std::remainder(std::atan2(to_goal.y(), to_goal.x()) - pose.yaw, 2.0 * M_PI)
                 : 0.0;
    // Rounded, so that facing north or south (cos(±pi/2) = ±6e-17) reads 0.
    out(2) = std::round(std::cos(pose.yaw) * 1e12) / 1e12;
    out(3) = to_goal.norm() / world.resolution();  // not clamped to goal_range_
  }

 private:
  static constexpr double kRange = 3.0;
  double goal_range_ = 4.0;
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::OverrangeSensor, qplan::Sensor, "overrange_sensor", "0.0.1",
                      "test: goal_distance and heading_cos read outside their bounds")
