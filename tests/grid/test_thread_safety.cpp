// The APIs documented as thread safe, called from several threads at once:
// Sensor::measure ("safe to call concurrently", qplan/sensor.hpp) for every
// in-tree sensor plugin on one shared world, and observation models that load
// feature augmenter plugins (qplan/grid/feature_augmenter.hpp) in several threads.
// Results must equal the serial ones bit for bit. The tsan preset runs these
// under ThreadSanitizer (docs/reliability.md); PluginLoader::create has its own
// concurrent test in test_plugin_loader.cpp.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/rng.hpp"
#include "qplan/sensor.hpp"

namespace qplan {
namespace {

constexpr int kThreads = 4;

const PluginLoader& loader() {
  static const PluginLoader instance({QPLAN_BUILD_PLUGIN_DIR});
  return instance;
}

/// A 21x21 map with a border of free cells and seeded single-cell obstacles.
GridMap sharedMap() {
  GridMap map(21, 21);
  Rng rng(7);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 21; ++x)
      if (rng.uniform01() < 0.2) map.setOccupied(x, y, true);
  return map;
}

struct Query {
  Pose2D pose;
  Eigen::Vector2d goal;
};

std::vector<Query> queries() {
  std::vector<Query> out;
  Rng rng(11);
  for (int i = 0; i < 400; ++i) {
    const double yaw = (static_cast<int>(rng.uniform01() * 8) - 3) * (M_PI / 4);
    out.push_back({{0.5 + rng.uniform01() * 20, 0.5 + rng.uniform01() * 20, yaw},
                   {0.5 + rng.uniform01() * 20, 0.5 + rng.uniform01() * 20}});
  }
  return out;
}

std::vector<Eigen::VectorXd> measureAll(const Sensor& sensor, const WorldQuery& world,
                                        const std::vector<Query>& qs) {
  const int dim = sensor.spec().features.dim();
  std::vector<Eigen::VectorXd> out;
  out.reserve(qs.size());
  for (const auto& q : qs) {
    Eigen::VectorXd v(dim);
    sensor.measure(world, q.pose, q.goal, v);
    out.push_back(v);
  }
  return out;
}

class SensorConcurrency : public ::testing::TestWithParam<std::string> {};

TEST_P(SensorConcurrency, MeasureFromSeveralThreadsEqualsSerial) {
  auto sensor = loader().create<Sensor>(GetParam());
  Params params("sensor");
  sensor->configure(params);
  const GridMap map = sharedMap();
  const grid::GridWorld world(map);
  const std::vector<Query> qs = queries();
  const std::vector<Eigen::VectorXd> serial = measureAll(*sensor, world, qs);

  std::vector<std::vector<Eigen::VectorXd>> parallel(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round) parallel[t] = measureAll(*sensor, world, qs);
    });
  for (auto& th : threads) th.join();

  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(parallel[t].size(), serial.size());
    for (std::size_t i = 0; i < qs.size(); ++i) {
      ASSERT_EQ(parallel[t][i].size(), serial[i].size());
      for (Eigen::Index k = 0; k < serial[i].size(); ++k) {
        // Bitwise: NaN-safe, and a sensor that races would differ somewhere.
        ASSERT_EQ(std::memcmp(&parallel[t][i][k], &serial[i][k], sizeof(double)), 0)
            << GetParam() << ": thread " << t << ", query " << i << ", feature " << k;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(InTreeSensors, SensorConcurrency,
                         ::testing::Values("sector3", "ego_patch"));

/// An observation model over sector3 with heading_one_hot, both loaded by name.
std::unique_ptr<grid::ObservationModel> augmentedModel() {
  auto sensor = loader().create<Sensor>("sector3");
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  Params environment("environment");
  environment.set("augmenters", std::vector<std::string>{"heading_one_hot"});
  auto model = std::make_unique<grid::ObservationModel>();
  model->configure(environment, std::move(sensor),
                   grid::loadFeatureAugmenters(environment, loader()));
  return model;
}

/// The raw observations of `model` at every query's pose (snapped to the lattice).
std::vector<Eigen::VectorXd> observeAll(grid::ObservationModel& model, const GridMap& map,
                                        const std::vector<Query>& qs) {
  const grid::GridWorld world(map);
  std::vector<Eigen::VectorXd> out;
  for (const auto& q : qs) {
    const GridCell cell = map.cellAt(Eigen::Vector2d(q.pose.x, q.pose.y));
    const GridCell goal = map.cellAt(q.goal);
    const GridPose pose{cell.x, cell.y,
                        grid::wrapHeading(static_cast<int>(std::lround(q.pose.yaw / (M_PI / 4))))};
    model.observe(world, pose, grid::toWorld(map, pose), map.cellCentre(goal), goal,
                  [](const GridPose&, int) { return true; });
    out.push_back(model.raw());
  }
  return out;
}

// Feature augmenter plugins loaded, configured and used by models built in
// several threads at once (the loader's dlopen bookkeeping, the shared
// library's reference count as models come and go).
TEST(FeatureAugmenterPlugins, ModelsLoadingThemFromSeveralThreadsObserveAsSerially) {
  const GridMap map = sharedMap();
  const std::vector<Query> qs = queries();
  const std::vector<Eigen::VectorXd> serial = observeAll(*augmentedModel(), map, qs);
  ASSERT_EQ(serial.front().size(), 13);
  std::atomic<long> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&] {
      for (int round = 0; round < 5; ++round) {
        const std::vector<Eigen::VectorXd> got = observeAll(*augmentedModel(), map, qs);
        for (std::size_t i = 0; i < serial.size(); ++i)
          if (got[i].size() != serial[i].size() ||
              std::memcmp(got[i].data(), serial[i].data(),
                          sizeof(double) * static_cast<std::size_t>(serial[i].size())) != 0)
            ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

}  // namespace
}  // namespace qplan
