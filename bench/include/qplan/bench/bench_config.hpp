#pragma once
// `qplan bench`, part 1 of 3: the bench YAML as a plain struct. Reads and
// validates everything (every key, map, scenario, generated task, plugin and
// weights file) before anything is run or written; bench_runner.hpp runs it,
// bench_report.hpp writes what it gives. The format: docs/ompl-bridge.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qplan/bench/bench_summary.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/planner_registry.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::bench {

/// One query: a start and goal cell on a map.
struct BenchTask {
  /// The task's index in its task set as the bench file defines it (the
  /// `task` column of results.csv); with --shard a shard holds only some.
  std::size_t index = 0;
  std::shared_ptr<const GridMap> map;  ///< the map the planners know
  /// With `new_obstacles`: the true world the planners execute in (`map`
  /// plus `new_obstacles`); null otherwise.
  std::shared_ptr<const GridMap> true_map;
  std::vector<GridCell> new_obstacles;
  std::string map_name;
  GridCell start, goal;
  double optimal = 0.0;  // octile, no corner cutting, map units, in the true world
  // The paper's three-action motion model can drive it at all (no corner
  // cutting, from the heading toward the goal): the ceiling of the learned
  // planners trained with the three actions (turning in place drives every
  // task grid A* solves).
  bool drivable = false;
};

struct TaskSet {
  std::string name;
  std::vector<BenchTask> tasks;
  /// `planners`: the indices into BenchConfig::planners run on this set
  /// (default: all, in file order).
  std::vector<std::size_t> planners;
};

/// Which part of a bench file a run covers (`qplan bench --task-set,
/// --planner, --shard`; docs/scale-out.md). The shard split: the tasks of the
/// selected task sets, counted across the sets in file order from 0, go to
/// shard k mod `shards`; a task runs all its (selected) planners in its shard,
/// under one Benchmark, as in a single-process run.
struct BenchSelection {
  std::vector<std::string> task_sets;  ///< empty: all
  std::vector<std::string> planners;   ///< empty: all
  int shard = 0;                       ///< 0 <= shard < shards
  int shards = 1;
};

struct BenchConfig {
  std::string path;  ///< the bench YAML
  /// FNV-1a of the config as written (after --set), the selection and
  /// inputs_hash: the `config_hash` of the run's manifest, run.json.
  std::string config_hash;
  /// FNV-1a of what the config points to, before the selection: every task
  /// (map cells, start, goal, unknown obstacles) and every learned planner's
  /// policy and environment sections and weights file. Equal in every shard
  /// of one bench (summary.json `inputs_hash`; `qplan merge` checks it).
  std::string inputs_hash;
  BenchSelection selection;
  /// The selected task sets in file order, with their selected planners and
  /// their task count before the shard split (also the sets a shard holds no
  /// task of): what `qplan merge` needs to put the shards back in order.
  struct PlannedTaskSet {
    SummaryTaskSet set;
    std::size_t tasks = 0;
  };
  std::vector<PlannedTaskSet> plan;
  std::uint32_t seed = 0;  ///< `seed`: generated tasks and OMPL's sampler
  /// `robot_radius`, cells (0: a point robot)
  double robot_radius = bridge::kDefaultRobotRadiusCells;
  double max_memory_mb = 4096;                 ///< `max_memory_mb`, the Benchmark request's
  double max_time_limit = 0.0;                 ///< the largest planner time limit, seconds
  double simplify_time = 0.0;                  ///< `simplify_time`, seconds (0: off)
  double progress_every = 10.0;                ///< `progress_every`, seconds between progress lines
  std::vector<bridge::PlannerEntry> planners;  ///< `planners`, in file order
  std::vector<TaskSet> task_sets;              ///< `task_sets`, in file order
};

/// Whether readBenchConfig seeds OMPL's global RNG (ompl::RNG::setSeed with
/// `seed` + 1) before it reads the planners, whose parameter checks construct
/// OMPL RNGs (planner_registry.hpp, "Seeding"): what a process that then
/// runs the bench needs, once. `Leave` for a process that only reads it.
enum class OmplSeeding { Leave, BeforePlanners };

/// The defaults of the top-level `time_limit` (seconds per query) and
/// `simplify_time`, which are those of every planner entry without its own.
inline constexpr double kDefaultPlannerTimeLimit = 1.0;
inline constexpr double kDefaultPlannerSimplifyTime = 0.0;

/// Loads `config_path` with the `--set` overrides applied. Throws
/// ConfigError / FileFormatError / PluginError naming the file and key.
BenchConfig readBenchConfig(const std::string& config_path,
                            const std::vector<std::string>& overrides,
                            const BenchSelection& selection = {},
                            OmplSeeding seeding = OmplSeeding::Leave);

}  // namespace qplan::bench
