#pragma once
// What the sensor checks share (sensor_checks.cpp, sensor_role_checks.cpp):
// building the sensor under test, the random scenes it is measured on, and
// the texts their messages use.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "check_support.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/sensor.hpp"

namespace qplan::check::detail {

PluginPtr<Sensor> makeSensor(const PluginLoader& loader, const std::string& plugin, Params& params);
/// The sensor under test, configured with its params (paramsOf).
PluginPtr<Sensor> makeSensor(const PluginUnderTest& p);

/// "(x,y,heading)".
std::string poseText(const GridPose& p);
/// "feature k 'name'" (the name when the spec gives one).
std::string featureText(const SensorSpec& spec, int k);

/// A random grid world with robot poses on free cells (headings multiples of
/// 45°, as on any grid) and goals within the sensor's default goal range.
struct SensorScene {
  GridMap map;
  std::vector<Pose2D> poses;
  std::vector<GridPose> grid_poses;
  std::vector<Eigen::Vector2d> goals;
};
/// 12 maps of at most 16x16 cells, 60 poses each (seeded: always the same);
/// about 5% of the goals lie under the robot.
std::vector<SensorScene> sensorScenes();

/// The goal roles' meaning (sensor_role_checks.cpp).
void goalRolesReadTheGoalsDistanceAndBearing(Context& ctx, const PluginUnderTest& p);

}  // namespace qplan::check::detail
