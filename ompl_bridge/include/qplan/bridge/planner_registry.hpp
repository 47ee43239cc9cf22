#pragma once
// PlannerRegistry: the planners of `qplan bench` as library API. Read a
// planner entry from a config section once (read), then make that planner for
// each task (PlannerEntry::make), wrapped in a BenchPlanner. A use, the
// built-in types (their keys: docs/ompl-bridge.md, "qplan bench", or
// `qplan plugins --params TYPE`) and how each meets unknown obstacles:
// docs/ompl-bridge.md, "PlannerRegistry: the bench's planners as a library".
//
// Errors: read() throws ConfigError naming file, line and key (every value is
// range-checked by Params); a learned type loads its policy there, once, so a
// bad plugin or weights file fails before any query.
//
// Precondition: call ompl::RNG::setSeed before read() (an `ompl` entry with
// `params` builds its planner, and so an ompl::RNG, to check them).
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
