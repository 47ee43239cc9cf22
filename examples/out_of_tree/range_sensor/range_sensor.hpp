#pragma once
// range8: an 8-ray range sensor, written out of qplan's tree against the
// installed qplan (find_package(qplan)). Eight rays at 45° steps relative to
// the robot's heading; each reads the distance, in steps of
// WorldQuery::resolution(), to the first occupied point on the ray, or 0 when
// nothing is occupied within `range` steps. Plus the goal distance (in the
// same steps) and the goal bearing, which grid_env's reward and the learned
// policies need.
#include <Eigen/Core>

#include <array>

#include "qplan/params.hpp"
#include "qplan/sensor.hpp"
#include "qplan/world.hpp"

namespace range_sensor {

/// Feature layout: the eight rays counter-clockwise from the heading, then the
/// goal distance and bearing. Consumers find them through the roles
/// makeRangeSensorSpec declares, never by position.
inline constexpr int kGoalDistance = 8;
inline constexpr int kGoalBearing = 9;
inline constexpr int kFeatureCount = 10;
/// For each feature index, the ray's angle relative to the heading in units of
/// 45° (CCW positive), or a sentinel for the goal features.
inline constexpr int kNotARay = 99;
inline constexpr std::array<int, kFeatureCount> kRayOfFeature = {0,  1,  2,  3,        4,
                                                                 -3, -2, -1, kNotARay, kNotARay};

/// The SensorSpec of a range8 sensor: bounds, names and feature roles.
/// Everything grid_env and PolicyPlanner read about the layout is filled in
/// here and nowhere else.
qplan::SensorSpec makeRangeSensorSpec(int range, double goal_distance_max);

class RangeSensor final : public qplan::Sensor {
 public:
  void configure(qplan::Params& params) override;
  qplan::SensorSpec spec() const override { return spec_; }
  void measure(const qplan::WorldQuery& world, const qplan::Pose2D& pose,
               const Eigen::Vector2d& goal, Eigen::Ref<Eigen::VectorXd> out) const override;

  /// Distance, in steps of `step`, from `origin` along `angle` to the first
  /// occupied sample point (k * step for k = 1..range), or 0 for none.
  static int castRay(const qplan::WorldQuery& world, const Eigen::Vector2d& origin, double angle,
                     double step, int range);

 private:
  int range_ = 5;
  qplan::SensorSpec spec_;
};

}  // namespace range_sensor
