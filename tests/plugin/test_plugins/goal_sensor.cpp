// A small valid sensor (an obstacle distance straight ahead, the goal's
// bearing and distance), compiled into deliberately broken plugins by
// tests/plugin/CMakeLists.txt (tests: test_cli_checks.cpp, test_cli_plugins.cpp).
// Switches:
//   TEST_PLUGIN_NAME     the name the descriptor declares (required)
//   TEST_SWAPPED_ROLES   the goal_distance role names the bearing feature and
//                        goal_bearing the distance: every bound holds, the
//                        meaning does not (check-plugin's role check; an inf
//                        reward in grid_env when the goal is straight ahead)
//   TEST_NAN_FACING_WEST the goal_bearing feature reads NaN whenever the robot
//                        faces west-ish (cos(yaw) < -0.5): check-plugin must
//                        refuse it naming the check, the feature and the value
//   TEST_OVERRANGE       readings leave their declared bounds on ordinary grid
//                        tasks (no defect check-plugin's bounds checks miss:
//                        train, eval and plan warn and count, test_cli_clipping.cpp):
//                        a feature 2 "heading_cos" (cos(yaw) rounded to 1e-12,
//                        bounds [0, 1], so below them facing west-ish) goes
//                        before "goal_distance", which is not clamped to its
//                        bound, param `goal_range` (default 4 cells)
//   TEST_FAULTS          measure() faults whenever the robot faces west-ish
//                        (cos(yaw) < -0.5), after printing one line on stdout;
//                        param `fault`: segv (default), abort, exit or hang;
//                        `fault_in_configure: true` faults in configure() instead
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "qplan/errors.hpp"
#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"

#ifndef TEST_PLUGIN_NAME
#error "define TEST_PLUGIN_NAME"
#endif

namespace qplan_test {

class GoalSensor final : public qplan::Sensor {
 public:
  void configure(qplan::Params& params) override {
#ifdef TEST_FAULTS
    fault_ = params.getChoice("fault", {"segv", "abort", "exit", "hang"}, "segv");
    if (params.getBool("fault_in_configure", false)) faultNow("configure");
#elif defined(TEST_OVERRANGE)
    goal_range_ = params.getDoubleIn("goal_range", 1.0, 1e6, 4.0);
#else
    (void)params;
#endif
  }
  qplan::SensorSpec spec() const override {
    qplan::SensorSpec s;
#ifdef TEST_OVERRANGE
    s.features.low = Eigen::Vector4d(0.0, -M_PI, 0.0, 0.0);
    s.features.high = Eigen::Vector4d(kRange, M_PI, 1.0, goal_range_);
    s.features.names = {"obstacle_ahead", "goal_bearing", "heading_cos", "goal_distance"};
#else
    s.features.low = Eigen::Vector3d(0.0, -M_PI, 0.0);
    s.features.high = Eigen::Vector3d(kRange, M_PI, goal_range_);
    s.features.names = {"obstacle_ahead", "goal_bearing", "goal_distance"};
#endif
    s.roles[qplan::feature_role::kObstacleDistance] = {0};
#ifdef TEST_SWAPPED_ROLES
    s.roles[qplan::feature_role::kGoalDistance] = {1};
    s.roles[qplan::feature_role::kGoalBearing] = {2};
#else
    s.roles[qplan::feature_role::kGoalBearing] = {1};
    s.roles[qplan::feature_role::kGoalDistance] = {kGoalDistanceIndex};
#endif
    s.obstacle_range = kRange;
    return s;
  }
  void measure(const qplan::WorldQuery& world, const qplan::Pose2D& pose,
               const Eigen::Vector2d& goal, Eigen::Ref<Eigen::VectorXd> out) const override {
#ifdef TEST_FAULTS
    if (std::cos(pose.yaw) < -0.5) faultNow("measure");
#endif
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
#ifdef TEST_NAN_FACING_WEST
    if (std::cos(pose.yaw) < -0.5) out(1) = std::numeric_limits<double>::quiet_NaN();
#endif
#ifdef TEST_OVERRANGE
    // Rounded, so that facing north or south (cos(±pi/2) = ±6e-17) reads 0.
    out(2) = std::round(std::cos(pose.yaw) * 1e12) / 1e12;
    out(kGoalDistanceIndex) = to_goal.norm() / world.resolution();  // not clamped
#else
    out(kGoalDistanceIndex) = std::min(to_goal.norm() / world.resolution(), goal_range_);
#endif
  }

 private:
#ifdef TEST_FAULTS
  [[noreturn]] void faultNow(const char* where) const {
    std::printf("goal_sensor: faulting (%s) in %s\n", fault_.c_str(), where);
    if (fault_ == "abort") std::abort();
    if (fault_ == "exit") std::exit(7);
    if (fault_ == "hang")
      for (;;) ::pause();
    volatile int* volatile nowhere = nullptr;
    *nowhere = 1;  // SIGSEGV
    std::abort();
  }
  std::string fault_ = "segv";
#endif
  static constexpr double kRange = 3.0;
#ifdef TEST_OVERRANGE
  static constexpr int kGoalDistanceIndex = 3;
  double goal_range_ = 4.0;
#else
  static constexpr int kGoalDistanceIndex = 2;
  double goal_range_ = 30.0;
#endif
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::GoalSensor, qplan::Sensor, TEST_PLUGIN_NAME, "0.0.1",
                      "test: a goal sensor with a deliberate defect")
