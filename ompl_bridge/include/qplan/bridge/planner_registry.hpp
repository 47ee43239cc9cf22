#pragma once
// The planners of `qplan bench` as library API: read a planner entry from a
// config section once (PlannerRegistry::read), then make that planner for
// each task (PlannerEntry::make), wrapped in a BenchPlanner
// (bench_planner.hpp). Usable outside the bench, e.g. to run the bench's
// "DoubleBPQ-qplan" on one's own queries:
//
//   PlannerRegistry registry;
//   PlannerEntry entry = registry.read("BPQ", config.child("planners").child("BPQ"), 1.0);
//   for (each task) {
//     auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
//     auto planner = entry.make(si, {map});   // cheap: the policy is loaded once
//     ...
//   }
//
// Built-in types and their keys (besides `type`, `time_limit` and
// `simplify_time`: seconds of OMPL path simplification after an exact solve,
// counted in the planner's time, 0 = off, default the bench's), each value
// range-checked by Params (ConfigError naming file, line and key):
//   grid_astar  GridAStarPlanner on the task's map, CornerCutting::Forbid;
//   ompl        `planner`: one of omplGeometricPlannerNames() (default: the
//               entry's name); `params`: a map of OMPL planner parameters
//               (ParamSet names, e.g. {range: 2.0}), checked at read time;
//   policy      PolicyPlanner: `config` (a training config) and `weights`
//               (paths relative to the section's file), `max_steps`
//               (1..1000000, default 300), `motion_validator_mask` (default
//               false);
//   hybrid      HybridPlanner: the policy keys, `global_planner` (grid_astar
//               or an OMPL planner name, default RRTConnect), `global_params`
//               (as `params`), `simplify_global` (default true, false
//               for grid_astar),
//               `global_simplify_time` (seconds, 0..60, default 0.1),
//               `waypoint_spacing` (cells, 0.5..100, default 3),
//               `max_replans` (0..100, default 3), `global_time` (seconds,
//               0.001..60, default 0.5), `turn_in_place` (default true),
//               `sensor_range` (cells, 0..100, default 3: what a re-plan
//               knows of obstacles the known map lacks);
//   grid_astar_replanning  ReplanningGridAStar (known_map_planners.hpp):
//               `sensor_range` (cells, 0..100, default 3).
// With unknown obstacles (PlannerTask::true_map set), the global-only types
// (grid_astar, ompl) plan on the known map and execute blind
// (BlindExecution); policy runs in the true world, which its sensor sees;
// hybrid plans globally on the known map, re-plans on a SensedMap and drives
// in the true world; grid_astar_replanning senses and re-plans.
// The learned types load their policy in read(), once (LoadedPolicy, shared by
// every planner the entry makes, under its threading rule), so a bad plugin
// or weights file fails there, before any query; their grid resolution and
// origin are the task map's.
//
// Seeding. read() of an `ompl` entry with `params` (or a hybrid one with
// `global_params`) builds that OMPL planner once to check them, and every
// OMPL planner constructs an ompl::RNG, which draws from OMPL's global seed
// generator. Call ompl::RNG::setSeed before read(), as `qplan bench` and
// `qplan plan` do: seeded later, OMPL prints "Random number generation
// already started", and ompl::RNG::getSeed() (the seed OMPL's Benchmark logs)
// stays the clock's.
//
// Not thread safe to add() while reading; read() and make() are const. The
// planners of one learned entry share a policy: use them from one thread at a
// time (loaded_policy.hpp).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include "qplan/bridge/bench_planner.hpp"
#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/params.hpp"

namespace qplan::bridge {

/// What a planner needs of a task beyond its SpaceInformation.
struct PlannerTask {
  /// The task's grid as the robot knows it (required by every built-in
  /// type): grid_astar searches it; the learned planners take their
  /// resolution and origin from it.
  std::shared_ptr<const GridMap> map;
  /// Unknown obstacles: the true world, which the SpaceInformation given to
  /// make() is built on; null when the known map is the world.
  std::shared_ptr<const GridMap> true_map;
  /// A SpaceInformation of a grid with the task's robot and space kind
  /// (required with true_map: the known map's and a belief's are built so).
  std::function<ompl::base::SpaceInformationPtr(const GridMap&)> world_of;
};

/// One planner entry of a config, ready to make a planner per task.
struct PlannerEntry {
  using InnerFactory = std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&,
                                                            const PlannerTask&)>;
  std::string name;            ///< the config key, and the name of its planners
  std::string type;            ///< "grid_astar", "ompl:<class>", "policy", "hybrid", ...
  double time_limit = 1.0;     ///< seconds per solve
  double simplify_time = 0.0;  ///< seconds of path simplification, 0 = off
  /// Plans without sensing: with unknown obstacles, make() builds the inner
  /// planner on the known map and executes its plan blind (BlindExecution).
  bool global_only = false;
  /// The learned types' policy, loaded once; null for the other types.
  std::shared_ptr<const LoadedPolicy> policy;
  /// The inner planner for one task, on `si`.
  InnerFactory make_inner;

  /// make_inner(si, task) (global-only types with task.true_map: on the
  /// known map's world, in a BlindExecution on si) in a BenchPlanner named `name` limited to
  /// `time_limit`. Throws what make_inner throws.
  std::shared_ptr<BenchPlanner> make(const ompl::base::SpaceInformationPtr& si,
                                     const PlannerTask& task) const;
};

class PlannerRegistry {
 public:
  /// Reads a type's own keys from the entry's section into `entry`: sets
  /// make_inner (and `policy`, or a more specific `type`, when it has them).
  /// Throws ConfigError (e.g. through Params::fail) on a bad key.
  using Reader = std::function<void(Params& section, PlannerEntry& entry)>;

  /// The built-in types, in this order: ompl, grid_astar, policy, hybrid,
  /// grid_astar_replanning.
  PlannerRegistry();
  /// Adds `type` (appended to types()) or replaces its reader.
  void add(const std::string& type, Reader reader);
  /// The type names, in registration order.
  const std::vector<std::string>& types() const { return types_; }

  /// Reads entry `name` from its `section`: `type` (required, one of
  /// types()), `time_limit` (seconds, 0.001..3600, default
  /// `default_time_limit`), `simplify_time` (seconds, 0..60, default
  /// `default_simplify_time`), the type's keys; then rejects unused keys.
  /// Throws ConfigError naming file, line and key; PluginError /
  /// FileFormatError / Error from a learned type's plugins or weights.
  PlannerEntry read(const std::string& name, Params section, double default_time_limit,
                    double default_simplify_time = 0.0) const;

 private:
  std::vector<std::string> types_;
  std::vector<Reader> readers_;
};

/// OMPL's geometric planners the `ompl` type builds, by class name:
/// RRTConnect, RRT, RRTstar, PRM, PRMstar, LazyPRM, BITstar, KPIECE1.
const std::vector<std::string>& omplGeometricPlannerNames();
/// OMPL planner parameters by ParamSet name, as strings.
using OmplParams = std::map<std::string, std::string>;
/// A new planner of class `name` (one of the above) on `si` with `params`
/// set over OMPL's defaults. Throws ConfigError naming the planner and the
/// known ones, or the parameter OMPL does not know or refuses.
ompl::base::PlannerPtr makeOmplGeometricPlanner(const std::string& name,
                                                const ompl::base::SpaceInformationPtr& si,
                                                const OmplParams& params = {});

}  // namespace qplan::bridge
