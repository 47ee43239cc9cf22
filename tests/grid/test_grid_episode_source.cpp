// GridEpisodeSource is an optional side interface of an Environment. Its key
// function lives in libqplan_grid.so, so dynamic_cast finds it on a plugin
// dlopen'ed with RTLD_LOCAL and built with hidden visibility: checked here
// through the real grid_env .so, as the runtime and `qplan bench` use it.
#include <gtest/gtest.h>

#include <cmath>

#include "qplan/environment.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/sensor.hpp"

namespace qplan {
namespace {

const PluginLoader& loader() {
  static const PluginLoader instance({QPLAN_BUILD_PLUGIN_DIR});
  return instance;
}

PluginPtr<Environment> loadGridEnv() {
  auto sensor = loader().create<Sensor>("sector3");
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  auto env = loader().create<Environment>("grid_env");
  Params params("environment");
  env->configure(params, std::move(sensor));
  return env;
}

TEST(GridEpisodeSource, FoundOnTheGridEnvPluginByDynamicCast) {
  const auto env = loadGridEnv();
  const GridEpisodeSource* source = gridEpisodeSource(*env);
  ASSERT_NE(source, nullptr) << "dynamic_cast across the dlopen boundary failed";
  env->reset(11);
  const GridEpisode* episode = gridEpisodeOf(*env);
  ASSERT_EQ(episode, &source->gridEpisode());
  EXPECT_EQ(episode->poses.size(), 1u);
  EXPECT_EQ(episode->poses.front(), episode->start);
  EXPECT_EQ(episode->map.width(), 21);
  env->step(grid::kForwardAction);
  EXPECT_EQ(gridEpisodeOf(*env), episode) << "the record is one object for the env's lifetime";
  EXPECT_EQ(episode->actions.size(), 1u);
}

TEST(GridEpisodeSource, EpisodeMetricsCrossTheBoundary) {
  const auto env = loadGridEnv();
  env->reset(12);
  const GridEpisode& episode = *gridEpisodeOf(*env);
  env->step(grid::kForwardAction);
  const EpisodeMetrics m = env->episodeMetrics(true);
  EXPECT_EQ(m.path_length, grid::pathLength(episode.poses));
  EXPECT_TRUE(std::isfinite(m.optimal_length));
  EXPECT_GT(m.optimal_steps, 0.0);
}

}  // namespace
}  // namespace qplan
