#include "task_generator.hpp"

#include <cmath>

#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {

TaskGenerator::TaskGenerator(TaskGeneratorConfig config) : config_(std::move(config)) {
  const double diagonal = std::hypot(config_.width - 1, config_.height - 1);
  if (config_.min_start_goal_distance > diagonal)
    throw ConfigError("min_start_goal_distance " + std::to_string(config_.min_start_goal_distance) +
                      " exceeds the map diagonal " + std::to_string(diagonal));
}

GridTask TaskGenerator::generate(std::uint64_t seed) {
  Rng rng(deriveSeed(seed, 0x7A5C));
  constexpr int kMaxDraws = 10000;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    GridTask task{GridMap(config_.width, config_.height), {}, {}};
    const GridCell start{rng.uniformInt(0, config_.width - 1),
                         rng.uniformInt(0, config_.height - 1)};
    const GridCell goal{rng.uniformInt(0, config_.width - 1),
                        rng.uniformInt(0, config_.height - 1)};
    if (start == goal ||
        std::hypot(goal.x - start.x, goal.y - start.y) < config_.min_start_goal_distance)
      continue;
    const int heading = config_.random_start_heading ? rng.uniformInt(0, grid::kHeadings - 1)
                                                     : grid::headingToward(start, goal);
    task.start = {start.x, start.y, heading};
    task.goal = goal;
    if (!reachability_.reachable(task.map, task.start, goal, config_.corner_cutting)) continue;
    return task;
  }
  throw Error("task generator '" + config_.kind + "': no solvable task in " +
              std::to_string(kMaxDraws) + " draws for seed " + std::to_string(seed));
}

}  // namespace qplan::plugins
