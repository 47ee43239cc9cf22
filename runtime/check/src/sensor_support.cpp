#include "sensor_support.hpp"

#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"

namespace qplan::check::detail {

PluginPtr<Sensor> makeSensor(const PluginLoader& loader, const std::string& plugin,
                             Params& params) {
  auto sensor = createPlugin<Sensor>(loader, plugin);
  configurePlugin(displayName(plugin), params, [&] { sensor->configure(params); });
  return sensor;
}
PluginPtr<Sensor> makeSensor(const PluginUnderTest& p) {
  Params params = paramsOf(p);
  return makeSensor(loaderOf(p), p.plugin, params);
}

std::string poseText(const GridPose& p) {
  return "(" + std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.heading) +
         ")";
}

std::string featureText(const SensorSpec& spec, int k) {
  std::string s = "feature " + std::to_string(k);
  if (static_cast<std::size_t>(k) < spec.features.names.size())
    s += " '" + spec.features.names[static_cast<std::size_t>(k)] + "'";
  return s;
}

std::vector<SensorScene> sensorScenes() {
  std::vector<SensorScene> scenes;
  Rng rng(20240601);
  for (int m = 0; m < 12; ++m) {
    SensorScene s;
    // At most 16x16: every goal lies within 30 cells, the default goal range
    // (farther goals are clipped by normalisation, by design).
    s.map = randomMap(rng, rng.uniformInt(4, 16), rng.uniformInt(4, 16), 0.05 * (m % 6));
    if (s.map.occupiedCount() == s.map.width() * s.map.height()) continue;
    for (int i = 0; i < 60; ++i) {
      const GridCell c = randomFreeCell(rng, s.map);
      const GridPose gp{c.x, c.y, rng.uniformInt(0, 7)};
      s.grid_poses.push_back(gp);
      s.poses.push_back(grid::toWorld(s.map, gp));
      GridCell g = randomFreeCell(rng, s.map);
      if (rng.bernoulli(0.05)) g = c;  // goal under the robot: bearing undefined, must not be NaN
      s.goals.push_back(s.map.cellCentre(g));
    }
    scenes.push_back(std::move(s));
  }
  return scenes;
}

}  // namespace qplan::check::detail
