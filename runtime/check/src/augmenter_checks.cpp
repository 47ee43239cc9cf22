// Feature augmenter checks: declared features; finite, in-bounds features
// along random grid walks; determinism (the same input twice, a second
// instance, another order); concurrency; no allocation; params; and the
// features grid_env observes when its `augmenters` names the plugin.
// Augmenters run inside a grid::ObservationModel over the default sensor
// (sector3) with a memory patch, so that visited cells accumulate.
#include <atomic>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "check_support.hpp"
#include "qplan/environment.hpp"
#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/normalize.hpp"
#include "qplan/sensor.hpp"

namespace qplan::check::detail {
namespace {

using Augmenter = std::shared_ptr<const grid::FeatureAugmenter>;

constexpr int kMemoryPatchRadius = 2;

Augmenter makeAugmenter(const PluginLoader& loader, const std::string& plugin, Params& params) {
  auto augmenter = createPlugin<grid::FeatureAugmenter>(loader, plugin);
  configurePlugin(displayName(plugin), params, [&] { augmenter->configure(params); });
  return Augmenter(std::move(augmenter));
}
Augmenter makeAugmenter(const PluginUnderTest& p) {
  Params params = paramsOf(p);
  return makeAugmenter(loaderOf(p), p.plugin, params);
}

PluginPtr<Sensor> makeDefaultSensor(const PluginLoader& loader) {
  auto sensor = loader.create<Sensor>(kDefaultEnvironmentSensor);
  Params params("sensor");
  configurePlugin(kDefaultEnvironmentSensor, params, [&] { sensor->configure(params); });
  return sensor;
}

/// An observation model whose last features are the augmenter's.
struct Observer {
  grid::ObservationModel model;
  Eigen::Index offset = 0;  // of the augmenter's first feature in raw()
  Eigen::Index dim = 0;
};
std::unique_ptr<Observer> makeObserver(const PluginUnderTest& p, const Augmenter& augmenter) {
  const std::string name = displayName(p.plugin);
  Params environment("check-plugin observation model");
  environment.set("memory_patch_radius", kMemoryPatchRadius);
  environment.set("augmenters", std::vector<std::string>{name});
  auto o = std::make_unique<Observer>();
  o->model.configure(environment, makeDefaultSensor(loaderOf(p)), {{name, augmenter, nullptr}});
  o->dim = augmenter->features().dim();
  o->offset = o->model.observationSpace().dim() - o->dim;
  return o;
}

/// A random walk of legal lattice steps and turns in place on a random map,
/// toward a goal.
struct Walk {
  GridMap map;
  GridCell goal;
  std::vector<GridPose> poses;
};
std::vector<Walk> randomWalks() {
  std::vector<Walk> walks;
  Rng rng(20240917);
  for (int m = 0; m < 10; ++m) {
    const GridMap map =
        randomMap(rng, rng.uniformInt(5, 16), rng.uniformInt(5, 16), 0.05 * (m % 5));
    if (map.occupiedCount() == map.width() * map.height()) continue;
    for (int w = 0; w < 6; ++w) {
      Walk walk{map, randomFreeCell(rng, map), {}};
      const GridCell start = rng.bernoulli(0.05) ? walk.goal : randomFreeCell(rng, map);
      walk.poses.push_back({start.x, start.y, rng.uniformInt(0, grid::kHeadings - 1)});
      for (int step = 0; step < 40; ++step) {
        std::vector<int> free;
        for (int a = 0; a < grid::kMaxGridActions; ++a)  // spins too: no walk is stuck
          if (!grid::stepCollides(map, walk.poses.back(), a, CornerCutting::Allow))
            free.push_back(a);
        if (free.empty()) break;
        const int a = free[rng.uniformIndex(free.size())];
        walk.poses.push_back(grid::kinematicStep(walk.poses.back(), a));
      }
      walks.push_back(std::move(walk));
    }
  }
  return walks;
}

std::string poseText(const GridPose& p) {
  return "(" + std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.heading) +
         ")";
}

/// Observes along `walk`, calling visit(pose index) after each observation.
template <class Visit>
void observeWalk(Observer& o, const Walk& walk, Visit&& visit) {
  const grid::GridWorld world(walk.map);
  o.model.resetEpisode(walk.map.width(), walk.map.height());
  for (std::size_t i = 0; i < walk.poses.size(); ++i) {
    const GridPose& pose = walk.poses[i];
    o.model.observe(world, pose, grid::toWorld(walk.map, pose), walk.map.cellCentre(walk.goal),
                    walk.goal, [&](const GridPose& from, int action) {
                      return !grid::stepCollides(walk.map, from, action, CornerCutting::Allow);
                    });
    visit(i);
  }
}

/// The augmenter's features at every pose of every walk, in walk order.
std::vector<Eigen::VectorXd> featuresAlong(Observer& o, const std::vector<Walk>& walks) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& walk : walks)
    observeWalk(o, walk,
                [&](std::size_t) { out.push_back(o.model.raw().segment(o.offset, o.dim)); });
  return out;
}

/// Calls `augmenter` on the input the model's last observation gave it.
void writeAt(const Observer& o, const grid::FeatureAugmenter& augmenter, const Walk& walk,
             const GridPose& pose, Eigen::Ref<Eigen::VectorXd> out) {
  const Pose2D world_pose = grid::toWorld(walk.map, pose);
  const Eigen::Vector2d goal_point = walk.map.cellCentre(walk.goal);
  const grid::AugmenterInput input{
      pose,   walk.goal, world_pose, goal_point, o.model.sensorSpec(), o.model.raw().head(o.offset),
      o.model};
  augmenter.write(input, out);
}

std::string featureText(const BoxSpace& space, Eigen::Index k) {
  std::string s = "feature " + std::to_string(k);
  if (static_cast<std::size_t>(k) < space.names.size())
    s += " '" + space.names[static_cast<std::size_t>(k)] + "'";
  return s;
}

void featuresAreConsistent(Context& ctx, const PluginUnderTest& p) {
  const BoxSpace f = makeAugmenter(p)->features();
  const int dim = f.dim();
  QC_ASSERT(dim > 0, "the augmenter declares no features");
  QC_ASSERT(f.high.size() == dim,
            "features().high has " << f.high.size() << " entries, low " << dim);
  QC_EXPECT(static_cast<int>(f.names.size()) == dim,
            f.names.size() << " feature names for " << dim << " features");
  const std::set<std::string> unique(f.names.begin(), f.names.end());
  QC_EXPECT(unique.size() == f.names.size(), "feature names must be unique");
  for (int i = 0; i < dim; ++i) {
    QC_EXPECT(
        std::isfinite(f.low(i)) && std::isfinite(f.high(i)),
        featureText(f, i) << ": bounds [" << f.low(i) << ", " << f.high(i) << "] are not finite");
    QC_EXPECT(f.low(i) < f.high(i), featureText(f, i)
                                        << ": low " << f.low(i) << " >= high " << f.high(i)
                                        << " (normalisation divides by the width)");
  }
}

void writeStaysWithinDeclaredBounds(Context& ctx, const PluginUnderTest& p) {
  const Augmenter augmenter = makeAugmenter(p);
  const BoxSpace f = augmenter->features();
  const auto o = makeObserver(p, augmenter);
  Eigen::VectorXd out(o->dim);
  long checked = 0;
  for (const auto& walk : randomWalks())
    observeWalk(*o, walk, [&](std::size_t i) {
      out.setConstant(std::numeric_limits<double>::quiet_NaN());
      writeAt(*o, *augmenter, walk, walk.poses[i], out);
      const std::string where = "pose " + poseText(walk.poses[i]) + " of a walk on a " +
                                std::to_string(walk.map.width()) + "x" +
                                std::to_string(walk.map.height()) + " map";
      for (Eigen::Index k = 0; k < o->dim; ++k) {
        QC_ASSERT(std::isfinite(out(k)), where << ": " << featureText(f, k) << " = " << out(k)
                                               << ", not written or not finite");
        QC_EXPECT(out(k) >= f.low(k) - 1e-9 && out(k) <= f.high(k) + 1e-9,
                  where << ": " << featureText(f, k) << " = " << out(k) << " outside [" << f.low(k)
                        << ", " << f.high(k) << "]");
      }
      QC_ASSERT(bitEqual(out, Eigen::VectorXd(o->model.raw().segment(o->offset, o->dim))),
                where << ": the same input twice gave other features");
      ++checked;
    });
  QC_EXPECT(checked > 1000, "only " << checked << " poses checked");
}

void writeIsDeterministic(Context& ctx, const PluginUnderTest& p) {
  const Augmenter first = makeAugmenter(p);
  const Augmenter second = makeAugmenter(p);
  const auto a = makeObserver(p, first);
  const auto b = makeObserver(p, second);
  const std::vector<Walk> walks = randomWalks();
  const std::vector<Eigen::VectorXd> reference = featuresAlong(*a, walks);
  const std::vector<Eigen::VectorXd> other_instance = featuresAlong(*b, walks);
  QC_ASSERT(other_instance.size() == reference.size(), "another number of observations");
  for (std::size_t k = 0; k < reference.size(); ++k)
    QC_ASSERT(bitEqual(other_instance[k], reference[k]),
              "observation " << k << ": a second instance gives other features");
  // The walks again, last first, on the first instance.
  std::size_t end = reference.size();
  for (auto walk = walks.rbegin(); walk != walks.rend(); ++walk) {
    const std::size_t begin = end - walk->poses.size();
    observeWalk(*a, *walk, [&](std::size_t i) {
      QC_ASSERT(bitEqual(Eigen::VectorXd(a->model.raw().segment(a->offset, a->dim)),
                         reference[begin + i]),
                "pose " << poseText(walk->poses[i])
                        << ": other features when the walks run in another order");
    });
    end = begin;
  }
  QC_EXPECT(end == 0u, end << " observations left over");
}

void writeIsSafeToCallConcurrently(Context& ctx, const PluginUnderTest& p) {
  const Augmenter shared = makeAugmenter(p);
  const std::vector<Walk> walks = randomWalks();
  const auto serial_observer = makeObserver(p, shared);
  const std::vector<Eigen::VectorXd> serial = featuresAlong(*serial_observer, walks);
  // One instance, as LoadedPolicy shares it; each thread its own model.
  std::vector<std::unique_ptr<Observer>> observers;
  for (int t = 0; t < 4; ++t) observers.push_back(makeObserver(p, shared));
  std::atomic<long> mismatches{0};
  std::vector<std::thread> threads;
  for (auto& o : observers)
    threads.emplace_back([&, observer = o.get()] {
      for (int round = 0; round < 2; ++round) {
        const std::vector<Eigen::VectorXd> got = featuresAlong(*observer, walks);
        for (std::size_t k = 0; k < serial.size(); ++k)
          if (k >= got.size() || !bitEqual(got[k], serial[k])) ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  QC_EXPECT(mismatches.load() == 0, mismatches.load()
                                        << " concurrent observations differ from the serial ones");
}

void writeDoesNotAllocate(Context& ctx, const PluginUnderTest& p) {
  const Augmenter augmenter = makeAugmenter(p);
  const auto o = makeObserver(p, augmenter);
  Eigen::VectorXd out(o->dim);
  std::size_t allocations = 0;
  const std::vector<Walk> walks = randomWalks();
  for (std::size_t w = 0; w < 10 && w < walks.size(); ++w)
    observeWalk(*o, walks[w], [&](std::size_t i) {
      const AllocationCount counter;
      writeAt(*o, *augmenter, walks[w], walks[w].poses[i], out);
      allocations += counter.count();
    });
  QC_EXPECT(allocations == 0u, "write() allocated " << allocations << " times");
}

void rejectsUnknownParams(Context& ctx, const PluginUnderTest& p) {
  const std::string name = displayName(p.plugin);
  expectUnknownKeyRejected(ctx, Params("augmenters entry"), name,
                           [&](Params& params) { makeAugmenter(loaderOf(p), p.plugin, params); });
}

void rejectsWronglyTypedParams(Context& ctx, const PluginUnderTest& p) {
  Params effective = paramsOf(p);
  makeAugmenter(loaderOf(p), p.plugin, effective);
  expectWronglyTypedScalarsRejected(
      ctx, effective, [&](Params& params) { makeAugmenter(loaderOf(p), p.plugin, params); });
}

void effectiveConfigReconfiguresIdentically(Context& ctx, const PluginUnderTest& p) {
  Params effective = paramsOf(p);
  const Augmenter first = makeAugmenter(loaderOf(p), p.plugin, effective);
  Params again = reparsed(effective);
  Augmenter second;
  try {
    second = makeAugmenter(loaderOf(p), p.plugin, again);
  } catch (const std::exception& e) {
    QC_ASSERT(false, "the effective configuration does not configure again: " << e.what()
                                                                              << "; it is:\n"
                                                                              << toYaml(effective));
  }
  const BoxSpace fa = first->features(), fb = second->features();
  QC_ASSERT(fa.dim() == fb.dim(), "another feature count");
  QC_EXPECT(bitEqual(fa.low, fb.low) && bitEqual(fa.high, fb.high), "other bounds");
  QC_EXPECT(fa.names == fb.names, "other feature names");
  const auto a = makeObserver(p, first);
  const auto b = makeObserver(p, second);
  const std::vector<Walk> walks = randomWalks();
  const std::vector<Walk> some(walks.begin(),
                               walks.begin() + std::min<std::size_t>(6, walks.size()));
  const std::vector<Eigen::VectorXd> from_a = featuresAlong(*a, some);
  const std::vector<Eigen::VectorXd> from_b = featuresAlong(*b, some);
  for (std::size_t k = 0; k < from_a.size(); ++k)
    QC_ASSERT(bitEqual(from_a[k], from_b[k]),
              "observation " << k << ": the reconfigured augmenter writes other features");
}

/// An environment section whose `augmenters` lists the plugin by name with
/// `params` (the plugin's, paramsOf) as its parameters.
Params gridEnvSection(const std::string& name, const Params& params) {
  std::string text = "augmenters:\n  - plugin: " + name + "\n";
  if (!params.keys().empty()) {
    std::istringstream lines(toYaml(params));
    for (std::string line; std::getline(lines, line);) text += "    " + line + "\n";
  }
  text += "generator: sparse\nmask: motion_valid\nmemory_patch_radius: " +
          std::to_string(kMemoryPatchRadius) + "\n";
  return parseConfig(text, "check-plugin grid_env section");
}

void gridEnvObservesItsFeaturesByName(Context& ctx, const PluginUnderTest& p) {
  if (isPluginPath(p.plugin))
    QC_SKIP("given as a file: grid_env loads augmenters by name from the search path");
  const PluginLoader& loader = loaderOf(p);
  auto env = loader.create<Environment>("grid_env");
  Params section = gridEnvSection(p.plugin, paramsOf(p));
  auto sensor = makeDefaultSensor(loader);
  configurePlugin("grid_env", section, [&] { env->configure(section, std::move(sensor)); });
  const grid::FeatureAugmenters* loaded = grid::featureAugmentersOf(*env);
  QC_ASSERT(loaded != nullptr && loaded->size() == 1u,
            "grid_env does not report the one augmenter it was given");
  const auto info = PluginLoader::libraryInfo(loaded->front().library.get());
  QC_EXPECT(info && info->name == p.plugin && info->kind == grid::FeatureAugmenter::kKind,
            "grid_env's augmenter is not the plugin '" << p.plugin << "' loaded from a file");

  // A second instance, observing the same poses, gives what grid_env observed.
  const Augmenter mirror = makeAugmenter(p);
  const auto o = makeObserver(p, mirror);
  const BoxSpace f = mirror->features();
  const BoxSpace space = env->observationSpace();
  QC_ASSERT(space.dim() == o->model.observationSpace().dim(),
            "grid_env observes " << space.dim() << " features, the sensor, memory patch and "
                                 << "augmenter give " << o->model.observationSpace().dim());
  QC_EXPECT(std::vector<std::string>(space.names.end() - o->dim, space.names.end()) == f.names,
            "grid_env's last feature names are not the augmenter's");
  Eigen::VectorXd expected(o->dim);
  long observed = 0;
  for (int seed = 0; seed < 8; ++seed) {
    const ResetResult start = env->reset(static_cast<std::uint64_t>(seed) * 7919 + 5);
    const GridEpisode* episode = gridEpisodeOf(*env);
    QC_ASSERT(episode != nullptr, "grid_env returned no grid episode");
    Walk walk{episode->map, episode->goal, {}};
    const grid::GridWorld world(walk.map);
    o->model.resetEpisode(walk.map.width(), walk.map.height());
    const auto compare = [&](const GridPose& pose, const Eigen::VectorXd& observation) {
      o->model.observe(world, pose, grid::toWorld(walk.map, pose), walk.map.cellCentre(walk.goal),
                       walk.goal, [&](const GridPose& from, int action) {
                         return !grid::stepCollides(walk.map, from, action, CornerCutting::Allow);
                       });
      normalizeInto(o->model.raw().segment(o->offset, o->dim), f, expected);
      ++observed;
      QC_ASSERT(bitEqual(Eigen::VectorXd(observation.tail(o->dim)), expected),
                "seed " << seed << ", pose " << poseText(pose)
                        << ": grid_env's observation does not end with the normalised features "
                           "of a second instance at that pose");
    };
    compare(episode->start, start.observation);
    Rng rng(static_cast<std::uint64_t>(seed) + 29);
    ActionMask mask = start.mask;
    for (int t = 0; t < 200 && !mask.none(); ++t) {
      const StepResult r = env->step(
          mask.nth(static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(mask.count())))));
      if (r.outcome != Outcome::Collision) compare(episode->poses.back(), r.observation);
      if (r.terminated || r.truncated) break;
      mask = r.mask;
    }
  }
  QC_EXPECT(observed > 50, "only " << observed << " observations compared");
}

}  // namespace

std::vector<Check> augmenterChecks() {
  return {
      makeCheck("FeaturesAreConsistent", "bounds finite and ordered, names unique, one per feature",
                featuresAreConsistent),
      makeCheck("WriteStaysWithinDeclaredBoundsAlongRandomGridWalks",
                "every feature written, finite and within its bounds at every pose of 60 random "
                "walks (steps and turns in place) on 10 maps (memory patch on), and the same "
                "input twice gives the same",
                writeStaysWithinDeclaredBounds),
      makeCheck("WriteIsDeterministic",
                "bit-identical features on a second instance and with the walks in another order",
                writeIsDeterministic),
      makeCheck("WriteIsSafeToCallConcurrently",
                "4 threads' models sharing one instance observe what a serial run observes",
                writeIsSafeToCallConcurrently),
      makeAllocationCheck("WriteDoesNotAllocate", "no heap allocation in write()",
                          writeDoesNotAllocate),
      makeCheck("RejectsUnknownParams", "an unknown key is a ConfigError naming key and plugin",
                rejectsUnknownParams),
      makeCheck("RejectsWronglyTypedParams",
                "every number or boolean given a string is a ConfigError naming the key",
                rejectsWronglyTypedParams),
      makeCheck("EffectiveConfigReconfiguresIdentically",
                "the config as used configures an identical augmenter",
                effectiveConfigReconfiguresIdentically),
      makeCheck("GridEnvObservesItsFeaturesWhenListedByName",
                "grid_env with `augmenters: [{plugin: NAME, ...}]` loads it, reports it, and "
                "observes its normalised features after the sensor's and the memory patch's",
                gridEnvObservesItsFeaturesByName),
  };
}

void preflightAugmenter(const PluginUnderTest& p) {
  makeAugmenter(p);
}

void configureAugmenterOn(const PluginUnderTest& p, Params& params) {
  makeAugmenter(loaderOf(p), p.plugin, params);
}

}  // namespace qplan::check::detail
