// Conformance suite: what every plugin of a kind must do, whatever it computes.
// In the spirit of Gymnasium's env_checker and OMPL's generic planner tests:
// the checks use only the interface headers and load the real .so files
// through PluginLoader, exactly as `qplan` does.
//
// To check a new plugin, add its name (and, where a kind needs it, a few
// parameters) to the list of its kind right below.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/environment.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"
#include "qplan/rng.hpp"
#include "qplan/sensor.hpp"
#include "test_util.hpp"

namespace {

// ============================================================================
// The plugins under test: one list per kind.
// ============================================================================

/// A plugin and the parameters it is configured with ("key=value" each).
struct PluginCase {
  std::string label;  // test-name suffix
  std::string plugin;
  std::vector<std::string> overrides;
};
void PrintTo(const PluginCase& c, std::ostream* os) {
  *os << c.label;
}

const std::vector<PluginCase> kSensorCases = {
    {"sector3", "sector3", {}},
    {"ego_patch", "ego_patch", {}},
    {"ego_patch_small_without_occupancy", "ego_patch", {"patch_radius=1", "occupancy_patch=false"}},
};

struct EnvironmentCase {
  std::string label;                   // test-name suffix
  std::string plugin;                  // environment plugin
  std::string sensor;                  // sensor plugin it is configured with
  std::vector<std::string> overrides;  // "key=value" applied to the environment's params
};
const std::vector<EnvironmentCase> kEnvironmentCases = {
    {"grid_env_sector3", "grid_env", "sector3", {}},
    {"grid_env_ego_patch", "grid_env", "ego_patch", {}},
    {"grid_env_forbid_masked",
     "grid_env",
     "sector3",
     {"corner_cutting=forbid", "mask=[table1,motion_valid]", "width=9", "height=7",
      "start_heading=random"}},
    // Short episodes, so that truncation (not only termination) is exercised.
    {"grid_env_truncating", "grid_env", "sector3", {"max_steps=6", "mask=motion_valid"}},
    {"grid_env_sparse", "grid_env", "sector3", {"generator=sparse"}},
    {"grid_env_dense_table1", "grid_env", "sector3", {"generator=dense", "mask=table1"}},
    {"grid_env_special_memory",
     "grid_env",
     "ego_patch",
     {"generator=special", "min_start_goal_distance=10", "mask=[sensor_rule,dead_end]",
      "memory_patch_radius=3"}},
    // Not a grid: its own WorldQuery, no GridEpisodeSource.
    {"point_world_sector3", "point_world", "sector3", {}},
    {"point_world_truncating", "point_world", "sector3", {"max_steps=5", "obstacles=4"}},
};
void PrintTo(const EnvironmentCase& c, std::ostream* os) {
  *os << c.label;
}

const std::vector<PluginCase> kPolicyCases = {
    {"double_bp_q", "double_bp_q", {}},
    {"double_bp_q_relu_two_layers", "double_bp_q", {"activation=relu", "hidden=[8,6]"}},
    {"double_q_tabular", "double_q_tabular", {}},
};

constexpr std::size_t kReplayCapacity = 16;  // every case below must configure this capacity
const std::vector<PluginCase> kReplayCases = {
    {"replay_uniform", "replay_uniform", {"capacity=16"}},
    {"replay_per", "replay_per", {"capacity=16"}},
    {"per_rank", "replay_per", {"capacity=16", "variant=rank"}},
};

// ============================================================================
// Shared helpers
// ============================================================================

using namespace qplan;
using qplan_test::TempDir;

const PluginLoader& loader() {
  static const PluginLoader instance({QPLAN_BUILD_PLUGIN_DIR});
  return instance;
}

/// Runs `fn`, expects a ConfigError and returns its message.
template <class Fn>
std::string configErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a ConfigError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected a ConfigError, nothing was thrown";
  return {};
}

bool bitEqual(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool bitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
bool bitEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// Params from "key=value" assignments.
Params paramsFrom(const std::vector<std::string>& overrides) {
  Params p("conformance test params");
  for (const auto& o : overrides) p.applyOverride(o);
  return p;
}

/// The effective configuration a plugin wrote back, as a fresh document (no
/// key marked used): what `qplan train` saves as config.yaml.
Params reparsed(const Params& effective) {
  return parseConfig(toYaml(effective), "effective.yaml");
}

/// Dotted paths of every number or boolean in an effective configuration:
/// each of these must be rejected when given a non-numeric string.
void collectTypedScalars(const Params::Node& map, const std::string& prefix,
                         std::vector<std::string>& out) {
  for (const auto& [key, child] : map.fields) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (child->kind == Params::Node::Kind::Map) {
      collectTypedScalars(*child, path, out);
    } else if (child->kind == Params::Node::Kind::Scalar && !child->quoted) {
      const std::string& s = child->scalar;
      char* end = nullptr;
      std::strtod(s.c_str(), &end);
      const bool number = !s.empty() && end && *end == '\0';
      if (number || s == "true" || s == "false") out.push_back(path);
    }
  }
}
std::vector<std::string> typedScalars(const Params& effective) {
  std::vector<std::string> out;
  collectTypedScalars(*effective.node(), "", out);
  return out;
}

/// A random grid map; borders and interior obstacles, about `density` full.
GridMap randomMap(Rng& rng, int width, int height, double density) {
  GridMap map(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) map.setOccupied(x, y, rng.bernoulli(density));
  return map;
}

GridCell randomFreeCell(Rng& rng, const GridMap& map) {
  for (;;) {
    const GridCell c{rng.uniformInt(0, map.width() - 1), rng.uniformInt(0, map.height() - 1)};
    if (!map.occupied(c)) return c;
  }
}

// ---- allocation counting (for "must not allocate" contracts) ---------------
// malloc and realloc are interposed for the whole process (plugins included),
// and counted only while an AllocationCounter is alive. operator new and
// Eigen's allocator both end in malloc.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(__SANITIZE_MEMORY__)
constexpr bool kCanCountAllocations = false;
#else
constexpr bool kCanCountAllocations = true;
#endif
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};

class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_count_allocations = true;
  }
  ~AllocationCounter() { g_count_allocations = false; }
  long count() const { return g_allocations.load(); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
};

}  // namespace

#if !(defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(__SANITIZE_MEMORY__))
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* malloc(std::size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(ptr, size);
}
}
#endif

namespace {

// ============================================================================
// Sensors
// ============================================================================

PluginPtr<Sensor> makeSensor(const std::string& name, Params& params) {
  auto sensor = loader().create<Sensor>(name);
  configurePlugin(name, params, [&] { sensor->configure(params); });
  return sensor;
}
PluginPtr<Sensor> makeSensor(const PluginCase& c) {
  Params params = paramsFrom(c.overrides);
  return makeSensor(c.plugin, params);
}

/// A random grid world with robot poses on free cells (headings multiples of
/// 45°, as on any grid) and goals within the sensor's default goal range.
struct SensorScene {
  GridMap map;
  std::vector<Pose2D> poses;
  std::vector<GridPose> grid_poses;
  std::vector<Eigen::Vector2d> goals;
};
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

class SensorConformance : public ::testing::TestWithParam<PluginCase> {};

TEST_P(SensorConformance, SpecIsConsistent) {
  const auto sensor = makeSensor(GetParam());
  const SensorSpec spec = sensor->spec();
  const int dim = spec.features.dim();
  ASSERT_GT(dim, 0);
  ASSERT_EQ(spec.features.high.size(), dim);
  if (!spec.features.names.empty()) {
    EXPECT_EQ(static_cast<int>(spec.features.names.size()), dim);
    std::set<std::string> unique(spec.features.names.begin(), spec.features.names.end());
    EXPECT_EQ(unique.size(), spec.features.names.size()) << "feature names must be unique";
  }
  for (int i = 0; i < dim; ++i) {
    EXPECT_TRUE(std::isfinite(spec.features.low(i))) << i;
    EXPECT_TRUE(std::isfinite(spec.features.high(i))) << i;
    EXPECT_LT(spec.features.low(i), spec.features.high(i))
        << "feature " << i << ": normalisation divides by the width";
  }
  std::set<int> obstacle(spec.featuresWithRole(feature_role::kObstacleDistance).begin(),
                         spec.featuresWithRole(feature_role::kObstacleDistance).end());
  EXPECT_EQ(obstacle.size(), spec.featuresWithRole(feature_role::kObstacleDistance).size())
      << "duplicate obstacle features";
  for (int i : spec.featuresWithRole(feature_role::kObstacleDistance)) {
    EXPECT_GE(i, 0);
    EXPECT_LT(i, dim);
  }
  if (!spec.featuresWithRole(feature_role::kObstacleDistance).empty()) {
    EXPECT_GT(spec.obstacle_range, 0.0);
    for (int i : spec.featuresWithRole(feature_role::kObstacleDistance))
      if (i >= 0 && i < dim) {
        EXPECT_LE(spec.features.low(i), 0.0) << "0 (nothing in range) must be a valid reading";
        EXPECT_GE(spec.features.high(i), spec.obstacle_range) << i;
      }
  }
  if (!spec.featuresWithRole(feature_role::kBlockedAction).empty()) {
    EXPECT_EQ(spec.featuresWithRole(feature_role::kBlockedAction).size(),
              static_cast<std::size_t>(grid::kActions));
    for (int i : spec.featuresWithRole(feature_role::kBlockedAction)) {
      EXPECT_GE(i, 0);
      EXPECT_LT(i, dim);
    }
  }
}

TEST_P(SensorConformance, MeasureStaysWithinDeclaredBoundsOnRandomGridPoses) {
  const auto sensor = makeSensor(GetParam());
  const SensorSpec spec = sensor->spec();
  const int dim = spec.features.dim();
  Eigen::VectorXd out(dim);
  long checked = 0;
  for (const auto& scene : sensorScenes()) {
    const grid::GridWorld world(scene.map);
    for (std::size_t i = 0; i < scene.poses.size(); ++i) {
      out.setConstant(std::numeric_limits<double>::quiet_NaN());
      sensor->measure(world, scene.poses[i], scene.goals[i], out);
      for (int k = 0; k < dim; ++k) {
        ASSERT_TRUE(std::isfinite(out(k))) << "feature " << k << " not written or not finite";
        EXPECT_GE(out(k), spec.features.low(k) - 1e-9)
            << "feature " << k << " pose (" << scene.grid_poses[i].x << "," << scene.grid_poses[i].y
            << "," << scene.grid_poses[i].heading << ")";
        EXPECT_LE(out(k), spec.features.high(k) + 1e-9)
            << "feature " << k << " pose (" << scene.grid_poses[i].x << "," << scene.grid_poses[i].y
            << "," << scene.grid_poses[i].heading << ")";
      }
      for (int k : spec.featuresWithRole(feature_role::kObstacleDistance)) {
        // "in steps, where 0 means nothing within range"
        EXPECT_GE(out(k), 0.0);
        EXPECT_LE(out(k), spec.obstacle_range);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST_P(SensorConformance, ObstacleFeaturesReadZeroOnlyWhenNothingIsInRange) {
  const auto sensor = makeSensor(GetParam());
  const SensorSpec spec = sensor->spec();
  if (spec.featuresWithRole(feature_role::kObstacleDistance).empty())
    GTEST_SKIP() << "no obstacle features";
  Eigen::VectorXd out(spec.features.dim());
  // A big empty map: nothing within range anywhere in the middle.
  GridMap empty(41, 41);
  const grid::GridWorld empty_world(empty);
  // The same map completely full: something at one step in every direction.
  GridMap full(41, 41);
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) full.setOccupied(x, y, true);
  const grid::GridWorld full_world(full);
  for (int h = 0; h < 8; ++h) {
    const Pose2D pose = grid::toWorld(empty, GridPose{20, 20, h});
    const Eigen::Vector2d goal = empty.cellCentre({25, 22});
    sensor->measure(empty_world, pose, goal, out);
    for (int k : spec.featuresWithRole(feature_role::kObstacleDistance))
      EXPECT_EQ(out(k), 0.0) << "heading " << h << " f" << k;
    sensor->measure(full_world, pose, goal, out);
    for (int k : spec.featuresWithRole(feature_role::kObstacleDistance)) {
      EXPECT_GT(out(k), 0.0) << "heading " << h << " f" << k;
      EXPECT_LE(out(k), 1.0) << "an occupied neighbour is one step away; heading " << h;
    }
  }
}

TEST_P(SensorConformance, ActionFeaturesReadOneExactlyWhenTheActionsTargetIsBlocked) {
  // SensorSpec: "for action a, the feature whose reading 1 means a's target is
  // blocked". Checked against the grid motion model's targets.
  const auto sensor = makeSensor(GetParam());
  const SensorSpec spec = sensor->spec();
  if (spec.featuresWithRole(feature_role::kBlockedAction).empty())
    GTEST_SKIP() << "declares no action features";
  ASSERT_EQ(spec.featuresWithRole(feature_role::kBlockedAction).size(),
            static_cast<std::size_t>(grid::kActions));
  Eigen::VectorXd out(spec.features.dim());
  long blocked = 0;
  for (const auto& scene : sensorScenes()) {
    const grid::GridWorld world(scene.map);
    for (std::size_t i = 0; i < scene.poses.size(); ++i) {
      sensor->measure(world, scene.poses[i], scene.goals[i], out);
      for (int a = 0; a < grid::kActions; ++a) {
        const GridPose target = grid::kinematicStep(scene.grid_poses[i], a);
        const bool occupied = scene.map.occupied(target.x, target.y);
        blocked += occupied;
        EXPECT_EQ(out(spec.featuresWithRole(feature_role::kBlockedAction)[a]) == 1.0, occupied)
            << "action " << a << " from (" << scene.grid_poses[i].x << "," << scene.grid_poses[i].y
            << "," << scene.grid_poses[i].heading << ")";
      }
    }
  }
  EXPECT_GT(blocked, 50) << "the scenes should contain blocked targets";
}

TEST_P(SensorConformance, MeasureIsDeterministic) {
  const auto a = makeSensor(GetParam());
  const auto b = makeSensor(GetParam());
  const int dim = a->spec().features.dim();
  const auto scenes = sensorScenes();
  std::vector<Eigen::VectorXd> first;
  for (const auto& scene : scenes) {
    const grid::GridWorld world(scene.map);
    for (std::size_t i = 0; i < scene.poses.size(); ++i) {
      Eigen::VectorXd out(dim);
      a->measure(world, scene.poses[i], scene.goals[i], out);
      first.push_back(out);
    }
  }
  // Again, in reverse order, on the same and on a second instance.
  std::size_t k = first.size();
  for (auto scene = scenes.rbegin(); scene != scenes.rend(); ++scene) {
    const grid::GridWorld world(scene->map);
    for (std::size_t i = scene->poses.size(); i-- > 0;) {
      --k;
      Eigen::VectorXd out_a(dim), out_b(dim);
      a->measure(world, scene->poses[i], scene->goals[i], out_a);
      b->measure(world, scene->poses[i], scene->goals[i], out_b);
      ASSERT_TRUE(bitEqual(out_a, first[k])) << "same instance, sample " << k;
      ASSERT_TRUE(bitEqual(out_b, first[k])) << "second instance, sample " << k;
    }
  }
  EXPECT_EQ(k, 0u);
}

TEST_P(SensorConformance, MeasureIsSafeToCallConcurrently) {
  const auto sensor = makeSensor(GetParam());
  const int dim = sensor->spec().features.dim();
  const auto scenes = sensorScenes();
  std::vector<Eigen::VectorXd> serial;
  for (const auto& scene : scenes) {
    const grid::GridWorld world(scene.map);
    for (std::size_t i = 0; i < scene.poses.size(); ++i) {
      Eigen::VectorXd out(dim);
      sensor->measure(world, scene.poses[i], scene.goals[i], out);
      serial.push_back(out);
    }
  }
  std::atomic<long> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      Eigen::VectorXd out(dim);
      for (int round = 0; round < 3; ++round) {
        std::size_t k = 0;
        for (const auto& scene : scenes) {
          const grid::GridWorld world(scene.map);
          for (std::size_t i = 0; i < scene.poses.size(); ++i, ++k) {
            sensor->measure(world, scene.poses[i], scene.goals[i], out);
            if (!bitEqual(out, serial[k])) ++mismatches;
          }
        }
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST_P(SensorConformance, RejectsUnknownParams) {
  auto sensor = loader().create<Sensor>(GetParam().plugin);
  Params params("sensor.yaml");
  params.set("definitely_not_a_key", 3);
  const std::string msg = configErrorOf(
      [&] { configurePlugin(GetParam().plugin, params, [&] { sensor->configure(params); }); });
  EXPECT_CONTAINS(msg, "definitely_not_a_key");
  EXPECT_CONTAINS(msg, GetParam().plugin);
}

TEST_P(SensorConformance, RejectsWronglyTypedParams) {
  Params effective = paramsFrom(GetParam().overrides);
  makeSensor(GetParam().plugin, effective);
  const auto keys = typedScalars(effective);
  for (const auto& key : keys) {
    SCOPED_TRACE(key);
    Params params = reparsed(effective);
    params.applyOverride(key + "=not_a_number");
    auto sensor = loader().create<Sensor>(GetParam().plugin);
    const std::string msg = configErrorOf(
        [&] { configurePlugin(GetParam().plugin, params, [&] { sensor->configure(params); }); });
    EXPECT_CONTAINS(msg, key);
  }
}

TEST_P(SensorConformance, EffectiveConfigReconfiguresIdentically) {
  Params effective = paramsFrom(GetParam().overrides);
  const auto a = makeSensor(GetParam().plugin, effective);
  Params again = reparsed(effective);
  PluginPtr<Sensor> b;
  ASSERT_NO_THROW(b = makeSensor(GetParam().plugin, again)) << toYaml(effective);
  const int dim = a->spec().features.dim();
  ASSERT_EQ(b->spec().features.dim(), dim);
  EXPECT_TRUE(bitEqual(a->spec().features.low, b->spec().features.low));
  EXPECT_TRUE(bitEqual(a->spec().features.high, b->spec().features.high));
  const auto scenes = sensorScenes();
  const grid::GridWorld world(scenes.front().map);
  Eigen::VectorXd out_a(dim), out_b(dim);
  for (std::size_t i = 0; i < scenes.front().poses.size(); ++i) {
    a->measure(world, scenes.front().poses[i], scenes.front().goals[i], out_a);
    b->measure(world, scenes.front().poses[i], scenes.front().goals[i], out_b);
    ASSERT_TRUE(bitEqual(out_a, out_b)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, SensorConformance, ::testing::ValuesIn(kSensorCases),
                         [](const ::testing::TestParamInfo<PluginCase>& param) {
                           return param.param.label;
                         });

// ============================================================================
// Environments
// ============================================================================

PluginPtr<Environment> makeEnvironment(const EnvironmentCase& c, Params& params) {
  Params sensor_params("sensor params");
  auto sensor = makeSensor(c.sensor, sensor_params);
  auto env = loader().create<Environment>(c.plugin);
  configurePlugin(c.plugin, params, [&] { env->configure(params, std::move(sensor)); });
  return env;
}
PluginPtr<Environment> makeEnvironment(const EnvironmentCase& c) {
  Params params = paramsFrom(c.overrides);
  return makeEnvironment(c, params);
}

struct StepRecord {
  int action = 0;
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  Outcome outcome = Outcome::Running;
  ActionMask mask;
};
struct EpisodeRecord {
  Eigen::VectorXd first_observation;
  ActionMask first_mask;
  std::vector<StepRecord> steps;
  std::vector<std::string> map_rows;
  std::vector<GridPose> poses;
};

/// Actions: mostly allowed ones (uniform over the mask), sometimes any action
/// (a disallowed one is still executed, per the interface).
int chooseAction(Rng& rng, const ActionMask& mask, int n) {
  if (!mask.none() && rng.bernoulli(0.85))
    return mask.nth(static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(mask.count()))));
  return rng.uniformInt(0, n - 1);
}

constexpr int kStepCap = 100000;  // no episode may run longer than this

/// Runs one episode, checking the per-step invariants on the way.
EpisodeRecord runEpisode(Environment& env, std::uint64_t seed, std::uint64_t action_seed,
                         const ResetOptions& options = {}) {
  EpisodeRecord rec;
  const int n = env.actionSpace().n;
  const BoxSpace space = env.observationSpace();
  const auto checkObservation = [&](const Eigen::VectorXd& obs, const char* where) {
    EXPECT_EQ(obs.size(), space.dim()) << where;
    for (int k = 0; k < obs.size() && k < space.dim(); ++k) {
      EXPECT_TRUE(std::isfinite(obs(k))) << where << " feature " << k;
      EXPECT_GE(obs(k), space.low(k)) << where << " feature " << k << " outside observationSpace";
      EXPECT_LE(obs(k), space.high(k)) << where << " feature " << k << " outside observationSpace";
      // environment.hpp: observations are normalised.
      EXPECT_GE(obs(k), 0.0) << where << " feature " << k << " not normalised";
      EXPECT_LE(obs(k), 1.0) << where << " feature " << k << " not normalised";
    }
  };
  const ResetResult start = env.reset(seed, options);
  checkObservation(start.observation, "reset");
  EXPECT_EQ(start.mask.size(), n) << "reset mask size";
  rec.first_observation = start.observation;
  rec.first_mask = start.mask;
  const GridEpisode* episode = gridEpisodeOf(env);
  const bool grid_based = episode != nullptr;
  if (episode) {
    EXPECT_TRUE(episode->actions.empty());
    EXPECT_EQ(episode->poses.size(), 1u);
    if (!episode->poses.empty()) {
      EXPECT_EQ(episode->poses.front(), episode->start);
    }
    EXPECT_EQ(episode->outcome, Outcome::Running);
    EXPECT_FALSE(episode->map.occupied(episode->start.cell())) << "start on an obstacle";
    EXPECT_FALSE(episode->map.occupied(episode->goal)) << "goal on an obstacle";
    EXPECT_NE(episode->start.cell(), episode->goal) << "task already solved at reset";
  }
  if (start.mask.none()) return rec;  // nothing legal to do; training skips such tasks
  Rng rng(action_seed);
  ActionMask mask = start.mask;
  for (int t = 0; t < kStepCap; ++t) {
    StepRecord s;
    s.action = chooseAction(rng, mask, n);
    const StepResult r = env.step(s.action);
    checkObservation(r.observation, "step");
    EXPECT_TRUE(std::isfinite(r.reward));
    EXPECT_FALSE(r.terminated && r.truncated) << "terminated and truncated both set";
    EXPECT_EQ(r.outcome == Outcome::Running, !r.terminated && !r.truncated)
        << "outcome " << toString(r.outcome) << " terminated " << r.terminated << " truncated "
        << r.truncated;
    if (r.outcome == Outcome::Success || r.outcome == Outcome::Collision) {
      EXPECT_TRUE(r.terminated) << toString(r.outcome) << " is a true end of the MDP";
    }
    if (r.outcome == Outcome::Truncated) {
      EXPECT_TRUE(r.truncated);
    }
    EXPECT_EQ(r.mask.size(), n) << "step mask size";
    s.observation = r.observation;
    s.reward = r.reward;
    s.terminated = r.terminated;
    s.truncated = r.truncated;
    s.outcome = r.outcome;
    s.mask = r.mask;
    rec.steps.push_back(s);
    if (grid_based) {
      EXPECT_EQ(gridEpisodeOf(env), episode) << "the episode record moved";
      EXPECT_EQ(episode->poses.size(), episode->actions.size() + 1);
      EXPECT_EQ(episode->actions.size(), rec.steps.size());
      if (!episode->actions.empty()) {
        EXPECT_EQ(episode->actions.back(), s.action);
      }
      if (episode->poses.size() >= 2) {
        const GridPose& before = episode->poses[episode->poses.size() - 2];
        EXPECT_EQ(episode->poses.back(), grid::kinematicStep(before, s.action))
            << "recorded pose does not follow the motion model";
        const bool collides =
            grid::stepCollides(episode->map, before, s.action, episode->corner_cutting);
        EXPECT_EQ(collides, r.outcome == Outcome::Collision);
        if (!collides) {
          EXPECT_EQ(episode->poses.back().cell() == episode->goal, r.outcome == Outcome::Success);
        }
      }
      if (r.terminated || r.truncated) {
        EXPECT_EQ(episode->outcome, r.outcome);
      }
    }
    if (r.terminated || r.truncated) break;
    mask = r.mask;
  }
  EXPECT_TRUE(!rec.steps.empty() && (rec.steps.back().terminated || rec.steps.back().truncated))
      << "episode did not end within " << kStepCap << " steps";
  if (episode) {
    rec.map_rows = episode->map.toRows();
    rec.poses = episode->poses;
  }
  return rec;
}

void expectSameEpisode(const EpisodeRecord& a, const EpisodeRecord& b, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(bitEqual(a.first_observation, b.first_observation)) << "reset observation";
  ASSERT_EQ(a.first_mask, b.first_mask);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    ASSERT_EQ(a.steps[t].action, b.steps[t].action) << "step " << t;
    ASSERT_TRUE(bitEqual(a.steps[t].observation, b.steps[t].observation)) << "step " << t;
    ASSERT_TRUE(bitEqual(a.steps[t].reward, b.steps[t].reward)) << "step " << t;
    ASSERT_EQ(a.steps[t].terminated, b.steps[t].terminated) << "step " << t;
    ASSERT_EQ(a.steps[t].truncated, b.steps[t].truncated) << "step " << t;
    ASSERT_EQ(a.steps[t].outcome, b.steps[t].outcome) << "step " << t;
    ASSERT_EQ(a.steps[t].mask, b.steps[t].mask) << "step " << t;
  }
  ASSERT_EQ(a.map_rows, b.map_rows);
  ASSERT_EQ(a.poses, b.poses);
}

class EnvironmentConformance : public ::testing::TestWithParam<EnvironmentCase> {};

TEST_P(EnvironmentConformance, SpacesAreConsistent) {
  const auto env = makeEnvironment(GetParam());
  const DiscreteSpace actions = env->actionSpace();
  EXPECT_GE(actions.n, 1);
  EXPECT_LE(actions.n, ActionMask::kMaxActions);
  if (!actions.names.empty()) {
    EXPECT_EQ(static_cast<int>(actions.names.size()), actions.n);
  }
  const BoxSpace obs = env->observationSpace();
  EXPECT_GT(obs.dim(), 0);
  EXPECT_EQ(obs.high.size(), obs.dim());
  if (!obs.names.empty()) {
    EXPECT_EQ(static_cast<int>(obs.names.size()), obs.dim());
  }
  for (int k = 0; k < obs.dim(); ++k) EXPECT_LE(obs.low(k), obs.high(k)) << k;
  if (gridEpisodeOf(*env) != nullptr) {
    EXPECT_EQ(actions.n, grid::kActions) << "grid episodes use the 3-action motion model";
  }
}

TEST_P(EnvironmentConformance, StepInvariantsHoldOverRandomEpisodes) {
  const auto env = makeEnvironment(GetParam());
  std::set<Outcome> seen;
  long steps = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const auto rec = runEpisode(*env, seed * 7919 + 1, seed + 100);
    if (::testing::Test::HasFatalFailure() || ::testing::Test::HasFailure()) return;
    if (!rec.steps.empty()) seen.insert(rec.steps.back().outcome);
    steps += static_cast<long>(rec.steps.size());
  }
  EXPECT_GT(steps, 60);
  EXPECT_TRUE(seen.count(Outcome::Collision) || seen.count(Outcome::Success))
      << "60 random episodes never ended in a collision or a success";
}

TEST_P(EnvironmentConformance, DetectDeadlockEpisodesKeepTheInvariants) {
  const auto env = makeEnvironment(GetParam());
  if (!env->capabilities().supports_deadlock) GTEST_SKIP() << "no deadlock support";
  for (std::uint64_t seed = 0; seed < 20; ++seed) runEpisode(*env, seed + 5, seed, {true});
}

TEST_P(EnvironmentConformance, ResetIsAPureFunctionOfTheSeed) {
  const auto env = makeEnvironment(GetParam());
  const auto other = makeEnvironment(GetParam());
  for (std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xFFFFFFFFFFULL, (3ULL << 56) | 17ULL}) {
    const ResetResult a = env->reset(seed);
    std::vector<std::string> rows_a;
    GridPose start_a;
    GridCell goal_a;
    if (gridEpisodeOf(*env)) {
      rows_a = gridEpisodeOf(*env)->map.toRows();
      start_a = gridEpisodeOf(*env)->start;
      goal_a = gridEpisodeOf(*env)->goal;
    }
    env->reset(seed + 1);  // something in between
    const ResetResult b = env->reset(seed);
    const ResetResult c = other->reset(seed);
    for (const ResetResult* r : {&b, &c}) {
      EXPECT_TRUE(bitEqual(a.observation, r->observation)) << seed;
      EXPECT_EQ(a.mask, r->mask) << seed;
    }
    for (const Environment* e : {env.get(), other.get()})
      if (gridEpisodeOf(*e)) {
        EXPECT_EQ(gridEpisodeOf(*e)->map.toRows(), rows_a) << seed;
        EXPECT_EQ(gridEpisodeOf(*e)->start, start_a) << seed;
        EXPECT_EQ(gridEpisodeOf(*e)->goal, goal_a) << seed;
      }
  }
}

TEST_P(EnvironmentConformance, SameSeedAndActionsGiveBitIdenticalEpisodes) {
  const auto env = makeEnvironment(GetParam());
  const auto other = makeEnvironment(GetParam());
  std::vector<EpisodeRecord> first;
  for (std::uint64_t i = 0; i < 12; ++i) first.push_back(runEpisode(*env, 1000 + i, 50 + i));
  // Same instance in another order, and a fresh instance.
  for (std::uint64_t i = 12; i-- > 0;) {
    expectSameEpisode(first[i], runEpisode(*env, 1000 + i, 50 + i), "same instance");
    expectSameEpisode(first[i], runEpisode(*other, 1000 + i, 50 + i), "second instance");
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST_P(EnvironmentConformance, StepAfterTheEpisodeEndedThrows) {
  const auto env = makeEnvironment(GetParam());
  const int n = env->actionSpace().n;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    runEpisode(*env, seed, seed);
    for (int a = 0; a < n; ++a) EXPECT_ANY_THROW(env->step(a)) << "seed " << seed;
  }
  // ... and a new reset makes stepping legal again.
  const ResetResult r = env->reset(3);
  if (!r.mask.none()) {
    EXPECT_NO_THROW(env->step(r.mask.nth(0)));
  }
}

TEST_P(EnvironmentConformance, StepBeforeAnyResetThrows) {
  const auto env = makeEnvironment(GetParam());
  EXPECT_ANY_THROW(env->step(0));
}

TEST_P(EnvironmentConformance, DeadlockMeansARepeatedPoseOrADeadEnd) {
  const auto env = makeEnvironment(GetParam());
  if (!env->capabilities().supports_deadlock || gridEpisodeOf(*env) == nullptr)
    GTEST_SKIP() << "needs deadlock support on a grid";
  int deadlocks = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const ResetResult start = env->reset(seed, ResetOptions{true});
    if (start.mask.none()) continue;
    // A fixed-action "policy": always the same allowed action when it can.
    const int preferred = static_cast<int>(seed % 3);
    ActionMask mask = start.mask;
    StepResult r;
    for (int t = 0; t < kStepCap; ++t) {
      const int a = mask.allowed(preferred) ? preferred : mask.nth(0);
      r = env->step(a);
      if (r.terminated || r.truncated) break;
      mask = r.mask;
    }
    ASSERT_NE(r.outcome, Outcome::Running);
    if (r.outcome != Outcome::Deadlock) continue;
    ++deadlocks;
    const auto& poses = gridEpisodeOf(*env)->poses;
    const bool repeated =
        std::find(poses.begin(), poses.end() - 1, poses.back()) != poses.end() - 1;
    EXPECT_TRUE(repeated || r.mask.none())
        << "seed " << seed << ": deadlock without a repeated pose or a dead end";
  }
  EXPECT_GT(deadlocks, 0) << "a fixed-action policy should loop at least once in 30 tasks";
}

TEST_P(EnvironmentConformance, RejectsUnknownParams) {
  Params params = paramsFrom(GetParam().overrides);
  params.set("definitely_not_a_key", 1);
  const std::string msg = configErrorOf([&] { makeEnvironment(GetParam(), params); });
  EXPECT_CONTAINS(msg, "definitely_not_a_key");
  EXPECT_CONTAINS(msg, GetParam().plugin);
  Params nested = paramsFrom(GetParam().overrides);
  nested.applyOverride("no_such_section.key=1");
  EXPECT_CONTAINS(configErrorOf([&] { makeEnvironment(GetParam(), nested); }), "no_such_section");
}

TEST_P(EnvironmentConformance, RejectsWronglyTypedParams) {
  Params effective = paramsFrom(GetParam().overrides);
  makeEnvironment(GetParam(), effective);
  const auto keys = typedScalars(effective);
  EXPECT_FALSE(keys.empty());
  for (const auto& key : keys) {
    SCOPED_TRACE(key);
    Params params = reparsed(effective);
    params.applyOverride(key + "=not_a_number");
    const std::string msg = configErrorOf([&] { makeEnvironment(GetParam(), params); });
    EXPECT_CONTAINS(msg, key);
  }
}

TEST_P(EnvironmentConformance, EffectiveConfigReconfiguresIdentically) {
  Params effective = paramsFrom(GetParam().overrides);
  const auto a = makeEnvironment(GetParam(), effective);
  Params again = reparsed(effective);
  PluginPtr<Environment> b;
  ASSERT_NO_THROW(b = makeEnvironment(GetParam(), again)) << toYaml(effective);
  for (std::uint64_t seed = 0; seed < 5; ++seed)
    expectSameEpisode(runEpisode(*a, seed, seed), runEpisode(*b, seed, seed), "reconfigured");
}

INSTANTIATE_TEST_SUITE_P(Plugins, EnvironmentConformance, ::testing::ValuesIn(kEnvironmentCases),
                         [](const ::testing::TestParamInfo<EnvironmentCase>& param) {
                           return param.param.label;
                         });

// ============================================================================
// Policies
// ============================================================================

constexpr int kObsDim = 5;
constexpr int kActionCount = 3;

PolicyContext policyContext(std::uint64_t seed) {
  PolicyContext c;
  c.observation_space.low = Eigen::VectorXd::Zero(kObsDim);
  c.observation_space.high = Eigen::VectorXd::Ones(kObsDim);
  c.observation_space.names = {"o0", "o1", "o2", "o3", "o4"};
  c.action_space = {kActionCount, {"left", "forward", "right"}};
  c.seed = seed;
  return c;
}

PluginPtr<Policy> makePolicy(const std::string& name, std::uint64_t seed, Params& params) {
  auto policy = loader().create<Policy>(name);
  const PolicyContext context = policyContext(seed);
  configurePlugin(name, params, [&] { policy->configure(params, context); });
  return policy;
}
PluginPtr<Policy> makePolicy(const PluginCase& c, std::uint64_t seed) {
  Params params = paramsFrom(c.overrides);
  return makePolicy(c.plugin, seed, params);
}

/// Every non-empty mask over 3 actions.
std::vector<ActionMask> allMasks() {
  std::vector<ActionMask> masks;
  for (std::uint64_t bits = 1; bits < (1u << kActionCount); ++bits)
    masks.push_back(ActionMask::fromBits(kActionCount, bits));
  return masks;
}

Eigen::VectorXd randomObservation(Rng& rng) {
  Eigen::VectorXd o(kObsDim);
  for (int k = 0; k < kObsDim; ++k) o(k) = rng.uniform01();
  return o;
}

/// A random batch: terminal samples may have an empty next mask (dead ends).
void randomBatch(Rng& rng, int size, bool weighted, Batch& b) {
  b.resize(kObsDim, size);
  for (int i = 0; i < size; ++i) {
    b.observations.col(i) = randomObservation(rng);
    b.next_observations.col(i) = randomObservation(rng);
    b.actions(i) = rng.uniformInt(0, kActionCount - 1);
    b.rewards(i) = rng.bernoulli(0.1) ? 10.0 * (rng.bernoulli(0.5) ? 1 : -1) : rng.normal();
    b.terminated(i) = rng.bernoulli(0.2) ? 1.0 : 0.0;
    const int lo = b.terminated(i) > 0 ? 0 : 1;
    b.next_masks[static_cast<std::size_t>(i)] =
        ActionMask::fromBits(kActionCount, static_cast<std::uint64_t>(rng.uniformInt(lo, 7)));
    b.weights(i) = weighted ? 0.1 + 0.9 * rng.uniform01() : 1.0;
    b.indices[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i);
  }
}

/// Greedy actions on a fixed probe set, for comparing two policies.
std::vector<int> greedyProbe(Policy& policy) {
  Rng obs_rng(777);
  Rng unused(0);
  std::vector<int> actions;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) actions.push_back(policy.act(o, m, ActMode::Greedy, unused));
  }
  return actions;
}

void learnSome(Policy& policy, int calls, std::uint64_t seed, int batch_size = 32) {
  Rng rng(seed);
  Batch batch;
  Eigen::VectorXd td(batch_size);
  for (int i = 0; i < calls; ++i) {
    randomBatch(rng, batch_size, policy.specs().uses_importance_weights, batch);
    policy.learn(batch, td);
  }
}

class PolicyConformance : public ::testing::TestWithParam<PluginCase> {
 protected:
  TempDir dir_{"qplan_policy"};
};

TEST_P(PolicyConformance, ActReturnsOnlyAllowedActionsForEveryMask) {
  const auto policy = makePolicy(GetParam(), 11);
  Rng obs_rng(1);
  Rng act_rng(2);
  for (int phase = 0; phase < 2; ++phase) {
    for (int i = 0; i < 60; ++i) {
      const Eigen::VectorXd o = randomObservation(obs_rng);
      for (const auto& m : allMasks())
        for (ActMode mode : {ActMode::Explore, ActMode::Greedy}) {
          const int a = policy->act(o, m, mode, act_rng);
          ASSERT_TRUE(m.allowed(a))
              << "action " << a << " mask bits " << m.bits() << " mode "
              << (mode == ActMode::Greedy ? "greedy" : "explore") << " phase " << phase;
        }
    }
    if (policy->specs().learns) learnSome(*policy, 200, 3);  // then again, after learning
  }
}

TEST_P(PolicyConformance, ExploreExploresWhenExploitationIsLow) {
  const auto policy = makePolicy(GetParam(), 11);
  const double rate = policy->exploitationRate();
  EXPECT_GE(rate, 0.0);
  EXPECT_LE(rate, 1.0);
  if (rate > 0.9) GTEST_SKIP() << "starts nearly greedy";
  Rng act_rng(5);
  const Eigen::VectorXd o = Eigen::VectorXd::Constant(kObsDim, 0.5);
  std::set<int> chosen;
  for (int i = 0; i < 300; ++i)
    chosen.insert(policy->act(o, ActionMask::all(kActionCount), ActMode::Explore, act_rng));
  EXPECT_EQ(chosen.size(), static_cast<std::size_t>(kActionCount));
}

TEST_P(PolicyConformance, GreedyIsDeterministicAndDrawsNothing) {
  const auto policy = makePolicy(GetParam(), 11);
  if (policy->specs().learns) learnSome(*policy, 30, 4);
  Rng obs_rng(9);
  Rng rng(123);
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) {
      Rng before = rng;
      const int a = policy->act(o, m, ActMode::Greedy, rng);
      EXPECT_EQ(rng.nextU64(), before.nextU64()) << "Greedy drew from the rng";
      for (int k = 0; k < 3; ++k) ASSERT_EQ(policy->act(o, m, ActMode::Greedy, rng), a);
    }
  }
}

TEST_P(PolicyConformance, LearnReturnsFiniteLossAndWritesEveryTdError) {
  const auto policy = makePolicy(GetParam(), 11);
  if (!policy->specs().learns) GTEST_SKIP() << "does not learn";
  Rng rng(21);
  for (int batch_size : {1, 7, 32, 7}) {
    Batch batch;
    randomBatch(rng, batch_size, policy->specs().uses_importance_weights, batch);
    Eigen::VectorXd td = Eigen::VectorXd::Constant(batch_size, std::nan(""));
    const std::int64_t calls = policy->learnCalls();
    const LearnResult r = policy->learn(batch, td);
    EXPECT_EQ(policy->learnCalls(), calls + 1);
    ASSERT_TRUE(std::isfinite(r.loss)) << batch_size;
    EXPECT_GE(r.loss, 0.0);
    double weighted = 0.0;
    for (int i = 0; i < batch_size; ++i) {
      ASSERT_TRUE(std::isfinite(td(i))) << "td_errors(" << i << ") not written";
      weighted += batch.weights(i) * td(i) * td(i);
    }
    // LearnResult: "weighted mean squared TD error of the batch".
    EXPECT_NEAR(r.loss, weighted / batch_size, 1e-9 * (1.0 + r.loss)) << batch_size;
    EXPECT_GE(policy->exploitationRate(), 0.0);
    EXPECT_LE(policy->exploitationRate(), 1.0);
  }
}

TEST_P(PolicyConformance, LearningChangesTheParameters) {
  const auto policy = makePolicy(GetParam(), 11);
  if (!policy->specs().learns) GTEST_SKIP() << "does not learn";
  const std::string before = dir_.file("before.w"), after = dir_.file("after.w");
  policy->save(before);
  learnSome(*policy, 20, 6);
  policy->save(after);
  EXPECT_NE(qplan_test::readFile(before), qplan_test::readFile(after));
}

TEST_P(PolicyConformance, SaveLoadRoundTripReproducesGreedyActions) {
  const auto trained = makePolicy(GetParam(), 11);
  if (trained->specs().learns) learnSome(*trained, 293, 8);  // not a multiple of a target period
  const std::string path = dir_.file("weights.w");
  trained->save(path);
  ASSERT_TRUE(std::filesystem::is_regular_file(path));
  const auto loaded = makePolicy(GetParam(), 99);  // other initial parameters
  loaded->load(path);
  EXPECT_EQ(greedyProbe(*loaded), greedyProbe(*trained));
  // Saving the loaded parameters again and loading those gives the same policy.
  const std::string again = dir_.file("again.w");
  loaded->save(again);
  const auto third = makePolicy(GetParam(), 5);
  third->load(again);
  EXPECT_EQ(greedyProbe(*third), greedyProbe(*trained));
  // No temporary files left beside the weights.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST_P(PolicyConformance, LoadRejectsMissingCorruptAndMismatchedFiles) {
  const auto policy = makePolicy(GetParam(), 11);
  const std::string good = dir_.file("good.w");
  policy->save(good);
  const std::string bytes = qplan_test::readFile(good);
  ASSERT_GT(bytes.size(), 16u);

  EXPECT_THROW(policy->load(dir_.file("missing.w")), Error);
  const std::string truncated = dir_.file("truncated.w");
  qplan_test::writeFile(truncated, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(policy->load(truncated), Error);
  const std::string flipped = dir_.file("flipped.w");
  std::string f = bytes;
  f[f.size() - 12] = static_cast<char>(f[f.size() - 12] ^ 0x5A);
  qplan_test::writeFile(flipped, f);
  EXPECT_THROW(policy->load(flipped), Error);
  const std::string garbage = dir_.file("garbage.w");
  qplan_test::writeFile(garbage, "not a weights file at all\n");
  EXPECT_THROW(policy->load(garbage), Error);
  // The message names the file.
  try {
    policy->load(truncated);
  } catch (const std::exception& e) {
    EXPECT_CONTAINS(std::string(e.what()), truncated);
  }
}

TEST_P(PolicyConformance, SameSeedGivesBitIdenticalLearning) {
  const auto a = makePolicy(GetParam(), 1234);
  const auto b = makePolicy(GetParam(), 1234);
  Rng batch_rng_a(77), batch_rng_b(77);
  Rng act_rng_a(5), act_rng_b(5);
  Rng obs_rng(6);
  Batch batch_a, batch_b;
  Eigen::VectorXd td_a(16), td_b(16);
  for (int i = 0; i < 60; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) {
      ASSERT_EQ(a->act(o, m, ActMode::Explore, act_rng_a),
                b->act(o, m, ActMode::Explore, act_rng_b))
          << "call " << i;
      ASSERT_EQ(a->act(o, m, ActMode::Greedy, act_rng_a), b->act(o, m, ActMode::Greedy, act_rng_b))
          << "call " << i;
    }
    if (!a->specs().learns) continue;
    randomBatch(batch_rng_a, 16, a->specs().uses_importance_weights, batch_a);
    randomBatch(batch_rng_b, 16, b->specs().uses_importance_weights, batch_b);
    const LearnResult la = a->learn(batch_a, td_a);
    const LearnResult lb = b->learn(batch_b, td_b);
    ASSERT_TRUE(bitEqual(la.loss, lb.loss)) << "learn call " << i;
    ASSERT_TRUE(bitEqual(td_a, td_b)) << "learn call " << i;
    ASSERT_TRUE(bitEqual(a->exploitationRate(), b->exploitationRate()));
  }
  a->save(dir_.file("a.w"));
  b->save(dir_.file("b.w"));
  EXPECT_EQ(qplan_test::readFile(dir_.file("a.w")), qplan_test::readFile(dir_.file("b.w")));
}

TEST_P(PolicyConformance, TheSeedSelectsTheInitialParameters) {
  const auto a = makePolicy(GetParam(), 1);
  const auto b = makePolicy(GetParam(), 2);
  if (!a->specs().learns) GTEST_SKIP() << "no learned parameters";
  a->save(dir_.file("a.w"));
  b->save(dir_.file("b.w"));
  if (a->specs().random_initialisation) {
    EXPECT_NE(qplan_test::readFile(dir_.file("a.w")), qplan_test::readFile(dir_.file("b.w")));
    return;
  }
  // A constant start must really be constant, and the seed must still matter
  // once learning draws from it.
  EXPECT_EQ(qplan_test::readFile(dir_.file("a.w")), qplan_test::readFile(dir_.file("b.w")));
  Rng rng(17);
  Batch batch;
  randomBatch(rng, 32, a->specs().uses_importance_weights, batch);
  Eigen::VectorXd td(32);
  for (int i = 0; i < 20; ++i) {
    a->learn(batch, td);
    b->learn(batch, td);
  }
  a->save(dir_.file("a.w"));
  b->save(dir_.file("b.w"));
  EXPECT_NE(qplan_test::readFile(dir_.file("a.w")), qplan_test::readFile(dir_.file("b.w")));
}

TEST_P(PolicyConformance, LearnAndActDoNotAllocateOnceWarmedUp) {
  if (!kCanCountAllocations) GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const auto policy = makePolicy(GetParam(), 11);
  Rng rng(31);
  Batch batch;
  randomBatch(rng, 32, policy->specs().uses_importance_weights, batch);
  Eigen::VectorXd td(32);
  const Eigen::VectorXd o = randomObservation(rng);
  Rng act_rng(1);
  if (policy->specs().learns) policy->learn(batch, td);  // warm-up on this batch size
  policy->act(o, ActionMask::all(kActionCount), ActMode::Greedy, act_rng);
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int i = 0; i < 10; ++i) {
      if (policy->specs().learns) policy->learn(batch, td);
      policy->act(o, ActionMask::all(kActionCount), ActMode::Explore, act_rng);
      policy->act(o, ActionMask::fromBits(kActionCount, 5), ActMode::Greedy, act_rng);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "learn()/act() allocated after warm-up";
}

TEST_P(PolicyConformance, RejectsUnknownParams) {
  auto policy = loader().create<Policy>(GetParam().plugin);
  Params params("policy.yaml");
  params.set("definitely_not_a_key", 0.5);
  const PolicyContext context = policyContext(1);
  const std::string msg = configErrorOf([&] {
    configurePlugin(GetParam().plugin, params, [&] { policy->configure(params, context); });
  });
  EXPECT_CONTAINS(msg, "definitely_not_a_key");
  EXPECT_CONTAINS(msg, GetParam().plugin);
}

TEST_P(PolicyConformance, RejectsWronglyTypedParams) {
  Params effective = paramsFrom(GetParam().overrides);
  makePolicy(GetParam().plugin, 1, effective);
  for (const auto& key : typedScalars(effective)) {
    SCOPED_TRACE(key);
    Params params = reparsed(effective);
    params.applyOverride(key + "=not_a_number");
    const std::string msg = configErrorOf([&] { makePolicy(GetParam().plugin, 1, params); });
    EXPECT_CONTAINS(msg, key);
  }
}

TEST_P(PolicyConformance, EffectiveConfigReconfiguresIdentically) {
  Params effective = paramsFrom(GetParam().overrides);
  const auto a = makePolicy(GetParam().plugin, 3, effective);
  Params again = reparsed(effective);
  PluginPtr<Policy> b;
  ASSERT_NO_THROW(b = makePolicy(GetParam().plugin, 3, again)) << toYaml(effective);
  a->save(dir_.file("a.w"));
  b->save(dir_.file("b.w"));
  EXPECT_EQ(qplan_test::readFile(dir_.file("a.w")), qplan_test::readFile(dir_.file("b.w")));
}

INSTANTIATE_TEST_SUITE_P(Plugins, PolicyConformance, ::testing::ValuesIn(kPolicyCases),
                         [](const ::testing::TestParamInfo<PluginCase>& param) {
                           return param.param.label;
                         });

// ============================================================================
// Replay buffers
// ============================================================================

constexpr int kReplayObsDim = 4;

PluginPtr<ReplayBuffer> makeReplay(const PluginCase& c, Params& params) {
  auto replay = loader().create<ReplayBuffer>(c.plugin);
  configurePlugin(c.plugin, params, [&] { replay->configure(params, kReplayObsDim); });
  return replay;
}
PluginPtr<ReplayBuffer> makeReplay(const PluginCase& c) {
  Params params = paramsFrom(c.overrides);
  return makeReplay(c, params);
}

/// Transition number `id`: every field encodes the id, so a sample can be
/// traced back to what was added and checked for internal consistency.
Transition transitionNumber(int id) {
  Transition t;
  t.observation = Eigen::VectorXd::Constant(kReplayObsDim, id);
  t.observation(1) = -id;
  t.next_observation = Eigen::VectorXd::Constant(kReplayObsDim, id + 0.5);
  t.action = id % 3;
  t.reward = 0.25 * id;
  t.terminated = id % 4 == 0;
  t.next_mask = ActionMask::fromBits(3, static_cast<std::uint64_t>(id % 7 + 1));
  return t;
}

/// Checks a sampled batch: right size, indices in range, and every sample is
/// one intact transition among the `live` ids. Returns the ids.
std::vector<int> checkBatch(const ReplayBuffer& replay, const Batch& b, int batch_size,
                            const std::set<int>& live) {
  std::vector<int> ids;
  EXPECT_EQ(b.size(), batch_size);
  EXPECT_EQ(b.observations.rows(), kReplayObsDim);
  EXPECT_EQ(b.observations.cols(), batch_size);
  EXPECT_EQ(b.next_observations.rows(), kReplayObsDim);
  EXPECT_EQ(b.next_observations.cols(), batch_size);
  EXPECT_EQ(b.rewards.size(), batch_size);
  EXPECT_EQ(b.terminated.size(), batch_size);
  EXPECT_EQ(b.weights.size(), batch_size);
  EXPECT_EQ(b.next_masks.size(), static_cast<std::size_t>(batch_size));
  EXPECT_EQ(b.indices.size(), static_cast<std::size_t>(batch_size));
  if (::testing::Test::HasFailure()) return ids;
  for (int i = 0; i < batch_size; ++i) {
    const int id = static_cast<int>(b.observations(0, i));
    const Transition t = transitionNumber(id);
    EXPECT_TRUE(live.count(id)) << "sample " << i << " is transition " << id
                                << ", which is not in the buffer";
    EXPECT_TRUE(bitEqual(Eigen::VectorXd(b.observations.col(i)), t.observation)) << i;
    EXPECT_TRUE(bitEqual(Eigen::VectorXd(b.next_observations.col(i)), t.next_observation)) << i;
    EXPECT_EQ(b.actions(i), t.action) << i;
    EXPECT_EQ(b.rewards(i), t.reward) << i;
    EXPECT_EQ(b.terminated(i), t.terminated ? 1.0 : 0.0) << i;
    EXPECT_EQ(b.next_masks[static_cast<std::size_t>(i)], t.next_mask) << i;
    EXPECT_LT(b.indices[static_cast<std::size_t>(i)], replay.capacity()) << i;
    EXPECT_TRUE(std::isfinite(b.weights(i)) && b.weights(i) > 0.0) << i;
    if (!replay.specs().prioritised) {
      EXPECT_EQ(b.weights(i), 1.0) << i;
    }
    ids.push_back(id);
  }
  // One slot holds one transition.
  for (int i = 0; i < batch_size; ++i)
    for (int j = 0; j < i; ++j)
      if (b.indices[static_cast<std::size_t>(i)] == b.indices[static_cast<std::size_t>(j)]) {
        EXPECT_EQ(ids[static_cast<std::size_t>(i)], ids[static_cast<std::size_t>(j)]);
      }
  return ids;
}

class ReplayConformance : public ::testing::TestWithParam<PluginCase> {};

TEST_P(ReplayConformance, SizeAndCapacityContract) {
  const auto replay = makeReplay(GetParam());
  ASSERT_EQ(replay->capacity(), kReplayCapacity);
  EXPECT_EQ(replay->size(), 0u);
  for (int id = 1; id <= static_cast<int>(3 * kReplayCapacity + 5); ++id) {
    replay->add(transitionNumber(id));
    EXPECT_EQ(replay->size(), std::min<std::size_t>(static_cast<std::size_t>(id), kReplayCapacity));
    EXPECT_EQ(replay->capacity(), kReplayCapacity);
  }
}

TEST_P(ReplayConformance, SampleFillsExactlyBatchSizeWithStoredTransitions) {
  const auto replay = makeReplay(GetParam());
  Rng rng(3);
  Batch batch;
  std::set<int> live;
  int next_id = 1;
  for (int round = 0; round < 6; ++round) {
    // Grow past capacity so that the oldest transitions are overwritten.
    for (int k = 0; k < 7; ++k) {
      replay->add(transitionNumber(next_id));
      live.insert(next_id);
      if (live.size() > kReplayCapacity) live.erase(live.begin());
      ++next_id;
    }
    ASSERT_EQ(replay->size(), live.size());
    for (int batch_size : {1, 5, 40}) {  // smaller and larger than size()
      SCOPED_TRACE("round " + std::to_string(round) + " batch " + std::to_string(batch_size));
      replay->sample(batch_size, rng, batch);  // the same Batch, resized between sizes
      const auto ids = checkBatch(*replay, batch, batch_size, live);
      if (::testing::Test::HasFailure()) return;
      Eigen::VectorXd td = Eigen::VectorXd::LinSpaced(batch_size, 0.1, 2.0);
      replay->updatePriorities(batch.indices, td);
      EXPECT_EQ(replay->size(), live.size());
    }
  }
}

TEST_P(ReplayConformance, SampleCoversTheWholeBuffer) {
  const auto replay = makeReplay(GetParam());
  for (int id = 1; id <= static_cast<int>(kReplayCapacity); ++id) replay->add(transitionNumber(id));
  Rng rng(4);
  Batch batch;
  std::set<int> seen;
  for (int i = 0; i < 50; ++i) {
    replay->sample(16, rng, batch);
    for (int k = 0; k < 16; ++k) seen.insert(static_cast<int>(batch.observations(0, k)));
  }
  EXPECT_EQ(seen.size(), kReplayCapacity) << "some stored transitions are never sampled";
}

TEST_P(ReplayConformance, SameRngSeedGivesIdenticalBatches) {
  const auto a = makeReplay(GetParam());
  const auto b = makeReplay(GetParam());
  for (int id = 1; id <= 23; ++id) {
    a->add(transitionNumber(id));
    b->add(transitionNumber(id));
  }
  Rng rng_a(99), rng_b(99), rng_c(100);
  Batch ba, bb, bc;
  bool any_difference = false;
  for (int round = 0; round < 5; ++round) {
    a->sample(32, rng_a, ba);
    b->sample(32, rng_b, bb);
    ASSERT_TRUE(bitEqual(ba.observations, bb.observations)) << round;
    ASSERT_TRUE(bitEqual(ba.next_observations, bb.next_observations)) << round;
    ASSERT_EQ(ba.actions, bb.actions) << round;
    ASSERT_TRUE(bitEqual(ba.rewards, bb.rewards)) << round;
    ASSERT_TRUE(bitEqual(ba.terminated, bb.terminated)) << round;
    ASSERT_TRUE(bitEqual(ba.weights, bb.weights)) << round;
    ASSERT_EQ(ba.indices, bb.indices) << round;
    ASSERT_EQ(ba.next_masks, bb.next_masks) << round;
    const Eigen::VectorXd td = ba.rewards.array() + 0.5;
    a->updatePriorities(ba.indices, td);
    b->updatePriorities(bb.indices, td);
    a->sample(32, rng_c, bc);  // another seed draws other samples
    any_difference = any_difference || bc.indices != ba.indices;
    b->sample(32, rng_c, bc);  // keep a and b in step
  }
  EXPECT_TRUE(any_difference) << "sampling ignores the rng";
}

TEST_P(ReplayConformance, SampleDoesNotAllocateOnceTheBatchIsSized) {
  if (!kCanCountAllocations) GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const auto replay = makeReplay(GetParam());
  for (int id = 1; id <= 30; ++id) replay->add(transitionNumber(id));
  Rng rng(8);
  Batch batch;
  replay->sample(32, rng, batch);  // sizes the batch
  Eigen::VectorXd td = Eigen::VectorXd::Ones(32);
  const Transition t = transitionNumber(77);
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int i = 0; i < 20; ++i) {
      replay->sample(32, rng, batch);
      replay->updatePriorities(batch.indices, td);
      replay->add(t);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "sample()/updatePriorities()/add() allocated";
}

TEST_P(ReplayConformance, RejectsUnknownParams) {
  Params params = paramsFrom(GetParam().overrides);
  params.set("definitely_not_a_key", 1);
  const std::string msg = configErrorOf([&] { makeReplay(GetParam(), params); });
  EXPECT_CONTAINS(msg, "definitely_not_a_key");
  EXPECT_CONTAINS(msg, GetParam().plugin);
}

TEST_P(ReplayConformance, RejectsWronglyTypedAndOutOfRangeParams) {
  Params effective = paramsFrom(GetParam().overrides);
  makeReplay(GetParam(), effective);
  const auto keys = typedScalars(effective);
  EXPECT_FALSE(keys.empty());
  for (const auto& key : keys) {
    SCOPED_TRACE(key);
    Params params = reparsed(effective);
    params.applyOverride(key + "=not_a_number");
    EXPECT_CONTAINS(configErrorOf([&] { makeReplay(GetParam(), params); }), key);
  }
  if (effective.has("capacity")) {
    for (const char* bad : {"capacity=0", "capacity=-5", "capacity=2.5"}) {
      Params params = reparsed(effective);
      params.applyOverride(bad);
      EXPECT_CONTAINS(configErrorOf([&] { makeReplay(GetParam(), params); }), "capacity") << bad;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, ReplayConformance, ::testing::ValuesIn(kReplayCases),
                         [](const ::testing::TestParamInfo<PluginCase>& param) {
                           return param.param.label;
                         });

}  // namespace
