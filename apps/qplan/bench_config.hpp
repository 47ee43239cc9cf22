#pragma once
// `qplan bench`, part 1 of 3: the bench YAML as a plain struct. Reads and
// validates everything (every key, map, scenario, generated task, plugin and
// weights file) before anything is run or written; bench_runner.hpp runs it,
// bench_report.hpp writes what it gives. The format: docs/ompl-bridge.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qplan/bridge/planner_registry.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::app {

/// One query: a start and goal cell on a map.
struct BenchTask {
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

struct BenchConfig {
  std::string path;                            ///< the bench YAML
  std::uint32_t seed = 0;                      ///< `seed`: generated tasks and OMPL's sampler
  double robot_radius = 0.25;                  ///< `robot_radius`, cells (0: a point robot)
  double max_memory_mb = 4096;                 ///< `max_memory_mb`, the Benchmark request's
  double max_time_limit = 0.0;                 ///< the largest planner time limit, seconds
  double simplify_time = 0.0;                  ///< `simplify_time`, seconds (0: off)
  double progress_every = 10.0;                ///< `progress_every`, seconds between progress lines
  std::vector<bridge::PlannerEntry> planners;  ///< `planners`, in file order
  std::vector<TaskSet> task_sets;              ///< `task_sets`, in file order
};

/// Loads `config_path` with the `--set` overrides applied. Throws
/// ConfigError / FileFormatError / PluginError naming the file and key.
BenchConfig readBenchConfig(const std::string& config_path,
                            const std::vector<std::string>& overrides);

}  // namespace qplan::app
