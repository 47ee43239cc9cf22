#pragma once
// Task generation: a map, a start pose and a goal cell as a pure function of a
// seed. Every task is checked solvable under the motion model.
#include <cstdint>
#include <string>

#include "qplan/grid/shortest_path.hpp"
#include "qplan/params.hpp"
#include "qplan/types.hpp"

namespace qplan::plugins {

struct GridTask {
  GridMap map;
  GridPose start;
  GridCell goal;
};

struct TaskGeneratorConfig {
  std::string kind = "empty";
  int width = 21;
  int height = 21;
  double min_start_goal_distance = 5.0;  // Euclidean, cells
  CornerCutting corner_cutting = CornerCutting::Allow;
  /// Paper §4.5 step 1: the first heading points at the goal. `random` draws
  /// one of the 8 headings instead (a training-distribution choice).
  bool random_start_heading = false;
};

class TaskGenerator {
 public:
  TaskGenerator() = default;
  explicit TaskGenerator(TaskGeneratorConfig config);
  /// Throws Error if no solvable task is found within a bounded number of
  /// draws (a config that asks for the impossible, e.g. min distance > diagonal).
  GridTask generate(std::uint64_t seed);
  const TaskGeneratorConfig& config() const { return config_; }

 private:
  TaskGeneratorConfig config_;
  grid::ReachabilityChecker reachability_;
};

}  // namespace qplan::plugins
