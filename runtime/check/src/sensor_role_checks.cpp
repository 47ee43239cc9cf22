// The goal roles checked for meaning, not only bounds: on the sensor scenes
// (at resolution 1 and again scaled to 0.25 with the origin moved), a
// `goal_distance` feature reads |goal - pose| / step and a `goal_bearing`
// feature the goal's bearing relative to the heading (sensor.hpp's
// feature_role). docs/plugins.md, "Checking a plugin", states the tolerances.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "sensor_support.hpp"

namespace qplan::check::detail {
namespace {

/// |reading - expected| allowed for a goal distance, relative to max(1, expected).
constexpr double kDistanceTolerance = 1e-6;
/// |reading - expected| allowed for a bearing (radians, the difference wrapped).
constexpr double kBearingTolerance = 1e-6;
/// Goals closer than this (in steps) have no bearing to check.
constexpr double kBearingUndefinedWithin = 1e-9;

/// The sensor's step in map units: its own `step` parameter when its
/// effective configuration has one greater than 0 (sector3's), else the
/// world's resolution, which is the step a grid sensor moves and measures in.
double sensorStep(const Params& effective, double resolution) {
  if (!effective.has("step")) return resolution;
  try {
    const double step = effective.getDouble("step");
    return step > 0.0 ? step : resolution;
  } catch (const ConfigError&) {
    return resolution;
  }
}

/// `map` with the same cells at another resolution and origin.
GridMap rescaled(const GridMap& map, double resolution, const Eigen::Vector2d& origin) {
  GridMap out(map.width(), map.height(), resolution, origin);
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) out.setOccupied(x, y, map.occupied(x, y));
  return out;
}

std::string pointText(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

/// The bearing of `to_goal` relative to `yaw`, in [-pi, pi].
double relativeBearing(double yaw, const Eigen::Vector2d& to_goal) {
  return std::remainder(std::atan2(to_goal.y(), to_goal.x()) - yaw, 2.0 * M_PI);
}

}  // namespace

void goalRolesReadTheGoalsDistanceAndBearing(Context& ctx, const PluginUnderTest& p) {
  Params effective = paramsOf(p);
  const auto sensor = makeSensor(loaderOf(p), p.plugin, effective);
  const SensorSpec spec = sensor->spec();
  const int dim = spec.features.dim();
  const auto valid = [&](const std::vector<int>& features) {
    std::vector<int> out;
    for (int k : features)
      if (k >= 0 && k < dim) out.push_back(k);  // SpecIsConsistent reports the others
    return out;
  };
  const std::vector<int> distance = valid(spec.featuresWithRole(feature_role::kGoalDistance));
  const std::vector<int> bearing = valid(spec.featuresWithRole(feature_role::kGoalBearing));
  if (distance.empty() && bearing.empty())
    QC_SKIP("declares neither goal_distance nor goal_bearing");
  Eigen::VectorXd out(dim);
  long compared = 0;
  for (const auto& scene : sensorScenes()) {
    for (const double resolution : {1.0, 0.25}) {
      const GridMap map =
          resolution == 1.0 ? scene.map : rescaled(scene.map, resolution, {-3.0, 2.0});
      const grid::GridWorld world(map);
      const double step = sensorStep(effective, resolution);
      for (std::size_t i = 0; i < scene.poses.size(); ++i) {
        const GridPose& grid_pose = scene.grid_poses[i];
        const Pose2D pose = grid::toWorld(map, grid_pose);
        // The scenes' goals are cell centres at resolution 1 and origin 0.
        const GridCell goal_cell{static_cast<int>(std::floor(scene.goals[i].x())),
                                 static_cast<int>(std::floor(scene.goals[i].y()))};
        const Eigen::Vector2d goal = map.cellCentre(goal_cell);
        sensor->measure(world, pose, goal, out);
        const Eigen::Vector2d to_goal = goal - Eigen::Vector2d(pose.x, pose.y);
        const std::string where = "resolution " + std::to_string(resolution).substr(0, 4) +
                                  ", pose " + poseText(grid_pose) + " at " +
                                  pointText({pose.x, pose.y}) + ", goal " + pointText(goal);
        for (int k : distance) {
          if (!std::isfinite(out(k))) continue;  // the bounds checks report it
          // Normalisation clips to the declared bounds, so a reading clipped
          // there (a far goal) means the same as the unclipped distance.
          const double low = spec.features.low(k), high = spec.features.high(k);
          const double expected = to_goal.norm() / step;
          const double reading = std::clamp(out(k), low, high);
          ++compared;
          QC_EXPECT(std::abs(reading - std::clamp(expected, low, high)) <=
                        kDistanceTolerance * std::max(1.0, expected),
                    where << ": " << featureText(spec, k) << " has role goal_distance and reads "
                          << out(k) << ", but |goal - pose| / step = " << expected << " (step "
                          << step << ")");
        }
        if (to_goal.norm() / step < kBearingUndefinedWithin) continue;
        for (int k : bearing) {
          if (!std::isfinite(out(k))) continue;
          const double expected = relativeBearing(pose.yaw, to_goal);
          ++compared;
          QC_EXPECT(std::abs(std::remainder(out(k) - expected, 2.0 * M_PI)) <= kBearingTolerance,
                    where << ": " << featureText(spec, k) << " has role goal_bearing and reads "
                          << out(k) << ", but the goal's bearing relative to the heading is "
                          << expected << " rad");
        }
      }
    }
  }
  QC_EXPECT(compared > 500, "only " << compared << " readings compared");
}

}  // namespace qplan::check::detail
