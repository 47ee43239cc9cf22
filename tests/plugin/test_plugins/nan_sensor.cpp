// A sensor that is valid except for one thing: feature 1 ("goal_bearing") is
// NaN whenever the robot faces west-ish (cos(yaw) < -0.5). `qplan
// check-plugin nan_sensor` must refuse it, naming the check, the feature and
// the value (tests/plugin/test_cli.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "qplan/errors.hpp"
#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"

namespace qplan_test {

class NanSensor final : public qplan::Sensor {
 public:
  void configure(qplan::Params& params) override {
    spare_ = params.getDoubleIn("value", 0.0, 1.0, 0.5);
  }
  qplan::SensorSpec spec() const override {
    qplan::SensorSpec s;
    s.features.low = Eigen::Vector4d(0.0, -M_PI, 0.0, 0.0);
    s.features.high = Eigen::Vector4d(kRange, M_PI, 1.0, kGoalRange);
    s.features.names = {"obstacle_ahead", "goal_bearing", "spare", "goal_distance"};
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
    const double bearing =
        to_goal.norm() > 0.0
            ? std::remainder(std::atan2(to_goal.y(), to_goal.x()) - pose.yaw, 2.0 * M_PI)
            : 0.0;
    out(1) = std::cos(pose.yaw) < -0.5 ? std::numeric_limits<double>::quiet_NaN()
                                       : std::clamp(bearing, -M_PI, M_PI);
    out(2) = spare_;
    out(3) = std::min(to_goal.norm() / world.resolution(), kGoalRange);
  }

 private:
  static constexpr double kRange = 3.0;
  static constexpr double kGoalRange = 30.0;
  double spare_ = 0.5;
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::NanSensor, qplan::Sensor, "nan_sensor", "0.0.1",
                      "test: feature goal_bearing is NaN when facing west")
