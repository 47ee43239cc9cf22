// Sensor checks: spec, bounds, obstacle and action features, determinism,
// concurrency, params, and the raw readings along real grid_env episodes
// (the goal roles' meaning: sensor_role_checks.cpp).
#include <atomic>
#include <cmath>
#include <limits>
#include <set>
#include <thread>

#include "check_support.hpp"
#include "qplan/action_choice.hpp"
#include "qplan/environment.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/normalize.hpp"
#include "qplan/sensor.hpp"
#include "sensor_support.hpp"

namespace qplan::check::detail {
namespace {

void specIsConsistent(Context& ctx, const PluginUnderTest& p) {
  const auto sensor = makeSensor(p);
  const SensorSpec spec = sensor->spec();
  const int dim = spec.features.dim();
  QC_ASSERT(dim > 0, "the sensor declares no features");
  QC_ASSERT(spec.features.high.size() == dim,
            "features.high has " << spec.features.high.size() << " entries, low " << dim);
  if (!spec.features.names.empty()) {
    QC_EXPECT(static_cast<int>(spec.features.names.size()) == dim,
              spec.features.names.size() << " feature names for " << dim << " features");
    std::set<std::string> unique(spec.features.names.begin(), spec.features.names.end());
    QC_EXPECT(unique.size() == spec.features.names.size(), "feature names must be unique");
  }
  for (int i = 0; i < dim; ++i) {
    QC_EXPECT(std::isfinite(spec.features.low(i)),
              featureText(spec, i) << ": low = " << spec.features.low(i) << " is not finite");
    QC_EXPECT(std::isfinite(spec.features.high(i)),
              featureText(spec, i) << ": high = " << spec.features.high(i) << " is not finite");
    QC_EXPECT(spec.features.low(i) < spec.features.high(i),
              featureText(spec, i)
                  << ": low " << spec.features.low(i) << " >= high " << spec.features.high(i)
                  << " (normalisation divides by the width)");
  }
  std::set<int> obstacle(spec.featuresWithRole(feature_role::kObstacleDistance).begin(),
                         spec.featuresWithRole(feature_role::kObstacleDistance).end());
  QC_EXPECT(obstacle.size() == spec.featuresWithRole(feature_role::kObstacleDistance).size(),
            "duplicate obstacle features");
  for (int i : spec.featuresWithRole(feature_role::kObstacleDistance))
    QC_EXPECT(i >= 0 && i < dim, "obstacle feature index " << i << " outside [0, " << dim << ")");
  if (!spec.featuresWithRole(feature_role::kObstacleDistance).empty()) {
    QC_EXPECT(spec.obstacle_range > 0.0, "obstacle_range " << spec.obstacle_range << " <= 0");
    for (int i : spec.featuresWithRole(feature_role::kObstacleDistance))
      if (i >= 0 && i < dim) {
        QC_EXPECT(spec.features.low(i) <= 0.0,
                  featureText(spec, i) << ": low " << spec.features.low(i)
                                       << " > 0, but 0 (nothing in range) must be a valid reading");
        QC_EXPECT(spec.features.high(i) >= spec.obstacle_range,
                  featureText(spec, i) << ": high " << spec.features.high(i) << " < obstacle_range "
                                       << spec.obstacle_range);
      }
  }
  if (!spec.featuresWithRole(feature_role::kBlockedAction).empty()) {
    QC_EXPECT(spec.featuresWithRole(feature_role::kBlockedAction).size() ==
                  static_cast<std::size_t>(grid::kActions),
              spec.featuresWithRole(feature_role::kBlockedAction).size()
                  << " action features for " << grid::kActions << " actions");
    for (int i : spec.featuresWithRole(feature_role::kBlockedAction))
      QC_EXPECT(i >= 0 && i < dim, "action feature index " << i << " outside [0, " << dim << ")");
  }
}

void measureStaysWithinDeclaredBounds(Context& ctx, const PluginUnderTest& p) {
  const auto sensor = makeSensor(p);
  const SensorSpec spec = sensor->spec();
  const int dim = spec.features.dim();
  Eigen::VectorXd out(dim);
  long checked = 0;
  for (const auto& scene : sensorScenes()) {
    const grid::GridWorld world(scene.map);
    for (std::size_t i = 0; i < scene.poses.size(); ++i) {
      out.setConstant(std::numeric_limits<double>::quiet_NaN());
      sensor->measure(world, scene.poses[i], scene.goals[i], out);
      const std::string where = "pose " + poseText(scene.grid_poses[i]);
      for (int k = 0; k < dim; ++k) {
        QC_ASSERT(std::isfinite(out(k)), where << ": " << featureText(spec, k) << " = " << out(k)
                                               << ", not written or not finite");
        QC_EXPECT(out(k) >= spec.features.low(k) - 1e-9, where << ": " << featureText(spec, k)
                                                               << " = " << out(k) << " below low "
                                                               << spec.features.low(k));
        QC_EXPECT(out(k) <= spec.features.high(k) + 1e-9, where << ": " << featureText(spec, k)
                                                                << " = " << out(k) << " above high "
                                                                << spec.features.high(k));
      }
      for (int k : spec.featuresWithRole(feature_role::kObstacleDistance)) {
        // "in steps, where 0 means nothing within range"
        QC_EXPECT(out(k) >= 0.0,
                  where << ": obstacle " << featureText(spec, k) << " = " << out(k) << " < 0");
        QC_EXPECT(out(k) <= spec.obstacle_range, where << ": obstacle " << featureText(spec, k)
                                                       << " = " << out(k) << " > obstacle_range "
                                                       << spec.obstacle_range);
      }
      ++checked;
    }
  }
  QC_EXPECT(checked > 500, "only " << checked << " poses checked");
}

void obstacleFeaturesReadZeroOnlyWhenNothingIsInRange(Context& ctx, const PluginUnderTest& p) {
  const auto sensor = makeSensor(p);
  const SensorSpec spec = sensor->spec();
  if (spec.featuresWithRole(feature_role::kObstacleDistance).empty())
    QC_SKIP("no obstacle features");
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
      QC_EXPECT(out(k) == 0.0, "empty map, heading " << h << ": " << featureText(spec, k) << " = "
                                                     << out(k) << ", expected 0");
    sensor->measure(full_world, pose, goal, out);
    for (int k : spec.featuresWithRole(feature_role::kObstacleDistance)) {
      QC_EXPECT(out(k) > 0.0, "full map, heading " << h << ": " << featureText(spec, k) << " = "
                                                   << out(k) << ", expected > 0");
      QC_EXPECT(out(k) <= 1.0, "full map, heading "
                                   << h << ": " << featureText(spec, k) << " = " << out(k)
                                   << ", but an occupied neighbour is one step away");
    }
  }
}

void actionFeaturesReadOneExactlyWhenBlocked(Context& ctx, const PluginUnderTest& p) {
  // SensorSpec: "for action a, the feature whose reading 1 means a's target is
  // blocked". Checked against the grid motion model's targets.
  const auto sensor = makeSensor(p);
  const SensorSpec spec = sensor->spec();
  if (spec.featuresWithRole(feature_role::kBlockedAction).empty())
    QC_SKIP("declares no action features");
  QC_ASSERT(spec.featuresWithRole(feature_role::kBlockedAction).size() ==
                static_cast<std::size_t>(grid::kActions),
            spec.featuresWithRole(feature_role::kBlockedAction).size()
                << " action features for " << grid::kActions << " actions");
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
        const double reading =
            out(spec.featuresWithRole(feature_role::kBlockedAction)[static_cast<std::size_t>(a)]);
        QC_EXPECT(
            (reading == 1.0) == occupied,
            "action " << a << " from " << poseText(scene.grid_poses[i]) << ": target "
                      << (occupied ? "blocked" : "free") << " but "
                      << featureText(spec,
                                     spec.featuresWithRole(
                                         feature_role::kBlockedAction)[static_cast<std::size_t>(a)])
                      << " reads " << reading);
      }
    }
  }
  QC_EXPECT(blocked > 50, "the scenes should contain blocked targets; " << blocked << " found");
}

void measureIsDeterministic(Context& ctx, const PluginUnderTest& p) {
  const auto a = makeSensor(p);
  const auto b = makeSensor(p);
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
      QC_ASSERT(bitEqual(out_a, first[k]), "same instance, sample " << k << ": another reading");
      QC_ASSERT(bitEqual(out_b, first[k]), "second instance, sample " << k << ": another reading");
    }
  }
  QC_EXPECT(k == 0u, k << " samples left over");
}

void measureIsSafeToCallConcurrently(Context& ctx, const PluginUnderTest& p) {
  const auto sensor = makeSensor(p);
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
  QC_EXPECT(mismatches.load() == 0, mismatches.load()
                                        << " concurrent readings differ from the serial ones");
}

void rejectsUnknownParams(Context& ctx, const PluginUnderTest& p) {
  const std::string name = displayName(p.plugin);
  expectUnknownKeyRejected(ctx, Params("sensor.yaml"), name, [&](Params& params) {
    auto sensor = createPlugin<Sensor>(loaderOf(p), p.plugin);
    configurePlugin(name, params, [&] { sensor->configure(params); });
  });
}

void rejectsWronglyTypedParams(Context& ctx, const PluginUnderTest& p) {
  Params effective = paramsOf(p);
  makeSensor(loaderOf(p), p.plugin, effective);
  expectWronglyTypedScalarsRejected(
      ctx, effective, [&](Params& params) { makeSensor(loaderOf(p), p.plugin, params); });
}

void effectiveConfigReconfiguresIdentically(Context& ctx, const PluginUnderTest& p) {
  Params effective = paramsOf(p);
  const auto a = makeSensor(loaderOf(p), p.plugin, effective);
  Params again = reparsed(effective);
  PluginPtr<Sensor> b;
  try {
    b = makeSensor(loaderOf(p), p.plugin, again);
  } catch (const std::exception& e) {
    QC_ASSERT(false, "the effective configuration does not configure again: " << e.what()
                                                                              << "; it is:\n"
                                                                              << toYaml(effective));
  }
  const int dim = a->spec().features.dim();
  QC_ASSERT(b->spec().features.dim() == dim, "another feature count");
  QC_EXPECT(bitEqual(a->spec().features.low, b->spec().features.low), "other lower bounds");
  QC_EXPECT(bitEqual(a->spec().features.high, b->spec().features.high), "other upper bounds");
  const auto scenes = sensorScenes();
  const grid::GridWorld world(scenes.front().map);
  Eigen::VectorXd out_a(dim), out_b(dim);
  for (std::size_t i = 0; i < scenes.front().poses.size(); ++i) {
    a->measure(world, scenes.front().poses[i], scenes.front().goals[i], out_a);
    b->measure(world, scenes.front().poses[i], scenes.front().goals[i], out_b);
    QC_ASSERT(bitEqual(out_a, out_b),
              "sample " << i << ": the reconfigured sensor reads otherwise");
  }
}

// ---- raw readings along grid_env episodes ----------------------------------

/// grid_env configurations the episodes run in: empty, sparse and dense maps;
/// the motion_valid mask keeps random legal actions from colliding at once.
const std::vector<std::vector<std::string>> kEpisodeEnvironments = {
    {"generator=empty", "mask=motion_valid"},
    {"generator=sparse", "mask=motion_valid"},
    {"generator=dense", "mask=motion_valid"},
};
constexpr int kEpisodeSeeds = 8;

void rawReadingsAlongGridEnvEpisodes(Context& ctx, const PluginUnderTest& p) {
  const PluginLoader& loader = loaderOf(p);
  long measured = 0;
  for (const auto& env_overrides : kEpisodeEnvironments) {
    std::string env_text = "grid_env";
    for (const auto& o : env_overrides) env_text += " " + o;
    // The environment gets one instance of the sensor; a second one, configured
    // the same way, measures the raw values on the episode's poses.
    auto env_sensor = makeSensor(p);
    const SensorSpec spec = env_sensor->spec();
    const auto sensor = makeSensor(p);
    auto env = loader.create<Environment>("grid_env");
    Params env_params = paramsFrom(env_overrides);
    try {
      configurePlugin("grid_env", env_params,
                      [&] { env->configure(env_params, std::move(env_sensor)); });
    } catch (const ConfigError& e) {
      QC_SKIP("grid_env cannot use this sensor: " << e.what());
    }
    const int dim = spec.features.dim();
    Eigen::VectorXd raw(dim), normalised(dim);
    for (int seed = 0; seed < kEpisodeSeeds; ++seed) {
      const ResetResult start = env->reset(static_cast<std::uint64_t>(seed) * 7919 + 3);
      const GridEpisode* episode = gridEpisodeOf(*env);
      QC_ASSERT(episode != nullptr, "grid_env returned no grid episode");
      const grid::GridWorld world(episode->map);
      const Eigen::Vector2d goal = episode->map.cellCentre(episode->goal);
      Rng rng(static_cast<std::uint64_t>(seed) + 17);
      // The environment measures at the start pose and after every step that
      // does not collide (a colliding step leaves the robot where it was).
      const auto checkPose = [&](const GridPose& pose, int step, const Eigen::VectorXd& obs) {
        raw.setConstant(std::numeric_limits<double>::quiet_NaN());
        sensor->measure(world, grid::toWorld(episode->map, pose), goal, raw);
        ++measured;
        const std::string where = env_text + ", seed " + std::to_string(seed) + ", step " +
                                  std::to_string(step) + ", pose " + poseText(pose);
        bool in_bounds = true;
        for (int k = 0; k < dim; ++k) {
          const double v = raw(k);
          if (!std::isfinite(v)) {
            in_bounds = false;
            QC_EXPECT(std::isfinite(v), where << ": " << featureText(spec, k) << " = " << v
                                              << ", not written or not finite");
          } else if (v < spec.features.low(k) - 1e-9 || v > spec.features.high(k) + 1e-9) {
            in_bounds = false;
            QC_EXPECT(false, where << ": " << featureText(spec, k) << " = " << v << " outside ["
                                   << spec.features.low(k) << ", " << spec.features.high(k) << "]");
          }
        }
        if (!in_bounds) return;
        // What the environment observed is the normalised reading of this pose.
        normalizeInto(raw, spec.features, normalised);
        QC_EXPECT(obs.size() >= dim && bitEqual(Eigen::VectorXd(obs.head(dim)), normalised),
                  where << ": the environment's observation is not the normalised reading of a "
                           "second, identically configured sensor instance");
      };
      checkPose(episode->start, 0, start.observation);
      if (start.mask.none()) continue;
      ActionMask mask = start.mask;
      for (int t = 1; t <= 100000; ++t) {
        const int action = randomAllowedAction(mask, rng);
        StepResult r;
        try {
          r = env->step(action);
        } catch (const NonFiniteError& e) {  // a reward from what the sensor's roles name
          QC_ASSERT(false, env_text << ", seed " << seed << ", step " << t << ": " << e.what());
        }
        if (r.outcome != Outcome::Collision) checkPose(episode->poses.back(), t, r.observation);
        if (ctx.failed()) return;
        if (r.terminated || r.truncated) break;
        mask = r.mask;
        if (mask.none()) break;
      }
    }
  }
  QC_EXPECT(measured > 100, "only " << measured << " poses measured");
}

}  // namespace

std::vector<Check> sensorChecks() {
  return {
      makeCheck("SpecIsConsistent", "bounds finite and ordered, names unique, indices in range",
                specIsConsistent),
      makeCheck("MeasureStaysWithinDeclaredBoundsOnRandomGridPoses",
                "every feature written, finite and within its bounds on 12 random maps",
                measureStaysWithinDeclaredBounds),
      makeCheck("ObstacleFeaturesReadZeroOnlyWhenNothingIsInRange",
                "obstacle features read 0 on an empty map and (0, 1] on a full one",
                obstacleFeaturesReadZeroOnlyWhenNothingIsInRange),
      makeCheck("ActionFeaturesReadOneExactlyWhenTheActionsTargetIsBlocked",
                "action features read 1 exactly when the motion model's target is blocked",
                actionFeaturesReadOneExactlyWhenBlocked),
      makeCheck("MeasureIsDeterministic", "bit-identical readings, any order, any instance",
                measureIsDeterministic),
      makeCheck("MeasureIsSafeToCallConcurrently",
                "4 threads on one instance read what a serial run reads",
                measureIsSafeToCallConcurrently),
      makeCheck("RejectsUnknownParams", "an unknown key is a ConfigError naming key and plugin",
                rejectsUnknownParams),
      makeCheck("RejectsWronglyTypedParams",
                "every number or boolean given a string is a ConfigError naming the key",
                rejectsWronglyTypedParams),
      makeCheck("EffectiveConfigReconfiguresIdentically",
                "the config as used configures an identical sensor",
                effectiveConfigReconfiguresIdentically),
      makeCheck("GoalRolesReadTheGoalsDistanceAndBearing",
                "goal_distance reads |goal - pose| / step and goal_bearing the relative bearing "
                "on the random poses, at resolutions 1 and 0.25",
                goalRolesReadTheGoalsDistanceAndBearing),
      makeCheck("RawReadingsAlongGridEnvEpisodesAreFiniteAndWithinBounds",
                "episodes of grid_env (empty, sparse, dense; 8 seeds; random legal actions): "
                "every raw reading finite, within bounds, and what grid_env observed",
                rawReadingsAlongGridEnvEpisodes),
  };
}

void preflightSensor(const PluginUnderTest& p) {
  makeSensor(p);
}

void configureSensorOn(const PluginUnderTest& p, Params& params) {
  makeSensor(loaderOf(p), p.plugin, params);
}

}  // namespace qplan::check::detail
