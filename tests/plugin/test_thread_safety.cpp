// The APIs documented as thread safe, called from several threads at once:
// Sensor::measure ("safe to call concurrently", qplan/sensor.hpp) for every
// in-tree sensor plugin on one shared world, and feature-augmenter
// registration ("registration is thread safe", qplan/grid/feature_augmenter.hpp).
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

class Constant final : public grid::FeatureAugmenter {
 public:
  int dim() const override { return 1; }
  void appendFeatures(BoxSpace& space) const override {
    const auto n = space.low.size();
    space.low.conservativeResize(n + 1);
    space.high.conservativeResize(n + 1);
    space.low[n] = 0.0;
    space.high[n] = 1.0;
    space.names.push_back("constant");
  }
  void write(const grid::AugmenterInput&, Eigen::Ref<Eigen::VectorXd> out) const override {
    out.setOnes();
  }
};

TEST(FeatureAugmenterRegistry, RegistrationFromSeveralThreads) {
  constexpr int kNames = 50;
  auto name = [](int t, int i) {
    return "thread_safety_" + std::to_string(t) + "_" + std::to_string(i);
  };
  auto factory = [](Params&) { return std::make_unique<Constant>(); };
  std::atomic<int> made{0};
  std::atomic<int> refused{0};
  std::atomic<int> neighbours_seen{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kNames; ++i) {
        grid::registerFeatureAugmenter(name(t, i), factory);
        try {
          grid::registerFeatureAugmenter(name(t, i), factory);  // taken: refused
        } catch (const std::invalid_argument&) {
          ++refused;
        }
        Params env("environment");
        if (grid::makeFeatureAugmenter(name(t, i), env)->dim() == 1) ++made;
        // A neighbour's name, registered or not yet (or already removed).
        try {
          Params other("environment");
          if (grid::makeFeatureAugmenter(name((t + 1) % kThreads, i), other)) ++neighbours_seen;
        } catch (const ConfigError&) {
        }
        (void)grid::featureAugmenterNames();
        if (i % 2 == 1) {
          EXPECT_TRUE(grid::unregisterFeatureAugmenter(name(t, i)));
        }
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(made.load(), kThreads * kNames);
  EXPECT_EQ(refused.load(), kThreads * kNames);
  EXPECT_LE(neighbours_seen.load(), kThreads * kNames);
  std::vector<std::string> ours;
  for (const auto& n : grid::featureAugmenterNames())
    if (n.rfind("thread_safety_", 0) == 0) ours.push_back(n);
  // The even-numbered names of every thread stay registered, the odd ones are gone.
  ASSERT_EQ(ours.size(), static_cast<std::size_t>(kThreads * kNames / 2));
  for (int t = 0; t < kThreads; ++t)
    for (int i = 0; i < kNames; ++i)
      EXPECT_EQ(grid::unregisterFeatureAugmenter(name(t, i)), i % 2 == 0) << name(t, i);
}

}  // namespace
}  // namespace qplan
