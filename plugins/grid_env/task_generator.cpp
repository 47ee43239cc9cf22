#include "task_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"

namespace qplan::plugins {

namespace {

int drawIn(Rng& rng, IntRange range) {
  return rng.uniformInt(range.min, range.max);
}

/// The axis direction closest to from -> to, and its left perpendicular.
struct AxisFrame {
  int ux, uy;  // along the start-goal line
  int px, py;  // across it
};

AxisFrame axisFrame(GridCell from, GridCell to) {
  const int dx = to.x - from.x;
  const int dy = to.y - from.y;
  AxisFrame f{};
  if (std::abs(dx) >= std::abs(dy)) {
    f.ux = dx >= 0 ? 1 : -1;
    f.uy = 0;
  } else {
    f.ux = 0;
    f.uy = dy >= 0 ? 1 : -1;
  }
  f.px = -f.uy;
  f.py = f.ux;
  return f;
}

GridCell pointOnLine(GridCell from, GridCell to, double t) {
  return {static_cast<int>(std::lround(from.x + t * (to.x - from.x))),
          static_cast<int>(std::lround(from.y + t * (to.y - from.y)))};
}

void occupy(GridMap& map, int x, int y) {
  if (map.inBounds(x, y)) map.setOccupied(x, y, true);
}

/// A "—" wall across the line through `centre`, shifted sideways by up to a cell.
void placeWall(GridMap& map, GridCell centre, const AxisFrame& f, const SpecialMapConfig& c,
               Rng& rng) {
  const int length = drawIn(rng, c.wall_length);
  const int shift = rng.uniformInt(-1, 1);
  const int first = -(length / 2) + shift;
  for (int k = first; k < first + length; ++k)
    occupy(map, centre.x + k * f.px, centre.y + k * f.py);
}

/// A U whose closed side is at `centre` and whose arms reach back toward the
/// start, so a robot heading for the goal drives into it.
void placeUTrap(GridMap& map, GridCell centre, const AxisFrame& f, const SpecialMapConfig& c,
                Rng& rng) {
  const int inner = drawIn(rng, c.trap_width);
  const int depth = drawIn(rng, c.trap_depth);
  const int left = -(inner / 2) - 1;
  const int right = left + inner + 1;
  for (int k = left; k <= right; ++k) occupy(map, centre.x + k * f.px, centre.y + k * f.py);
  for (int j = 1; j <= depth; ++j) {
    occupy(map, centre.x + left * f.px - j * f.ux, centre.y + left * f.py - j * f.uy);
    occupy(map, centre.x + right * f.px - j * f.ux, centre.y + right * f.py - j * f.uy);
  }
}

}  // namespace

double defaultObstacleDensity(const std::string& kind) {
  if (kind == "sparse") return 0.07;
  if (kind == "dense") return 0.20;
  return 0.0;
}

void placeSpecialObstacles(GridMap& map, GridCell start, GridCell goal, SpecialShape shape,
                           const SpecialMapConfig& config, Rng& rng) {
  const AxisFrame f = axisFrame(start, goal);
  switch (shape) {
    case SpecialShape::Wall:
      placeWall(map, pointOnLine(start, goal, 0.35 + 0.3 * rng.uniform01()), f, config, rng);
      break;
    case SpecialShape::UTrap:
      placeUTrap(map, pointOnLine(start, goal, 0.45 + 0.25 * rng.uniform01()), f, config, rng);
      break;
    case SpecialShape::Mixed:
      placeWall(map, pointOnLine(start, goal, 0.25 + 0.1 * rng.uniform01()), f, config, rng);
      placeUTrap(map, pointOnLine(start, goal, 0.6 + 0.15 * rng.uniform01()), f, config, rng);
      break;
  }
}

TaskGenerator::TaskGenerator(TaskGeneratorConfig config) : config_(std::move(config)) {
  const double diagonal = std::hypot(config_.width - 1, config_.height - 1);
  if (config_.min_start_goal_distance > diagonal)
    throw ConfigError("min_start_goal_distance " + std::to_string(config_.min_start_goal_distance) +
                      " exceeds the map diagonal " + std::to_string(diagonal));
  if (config_.kind != "empty" && config_.kind != "sparse" && config_.kind != "dense" &&
      config_.kind != "special")
    throw ConfigError("unknown map kind '" + config_.kind +
                      "' (expected empty, sparse, dense or special)");
  if (config_.obstacle_density < 0.0 || config_.obstacle_density > 0.9)
    throw ConfigError("obstacle_density must be in [0, 0.9]");
  if (config_.kind == "special" && config_.special.shapes.empty())
    throw ConfigError("special maps need at least one shape");
}

void TaskGenerator::placeObstacles(GridTask& task, Rng& rng) {
  if (config_.kind == "special") {
    const auto& shapes = config_.special.shapes;
    const SpecialShape shape = shapes[rng.uniformIndex(shapes.size())];
    placeSpecialObstacles(task.map, task.start.cell(), task.goal, shape, config_.special, rng);
    return;
  }
  const int cells = config_.width * config_.height;
  const int count = static_cast<int>(std::lround(config_.obstacle_density * cells));
  if (count == 0) return;
  // A partial Fisher-Yates shuffle: `count` distinct cells, start and goal excluded.
  cell_order_.resize(static_cast<std::size_t>(cells));
  for (int i = 0; i < cells; ++i) cell_order_[static_cast<std::size_t>(i)] = i;
  const int start_index = task.start.y * config_.width + task.start.x;
  const int goal_index = task.goal.y * config_.width + task.goal.x;
  int placed = 0;
  for (int i = 0; i < cells && placed < count; ++i) {
    const auto j =
        static_cast<std::size_t>(i) + rng.uniformIndex(static_cast<std::uint64_t>(cells - i));
    std::swap(cell_order_[static_cast<std::size_t>(i)], cell_order_[j]);
    const int index = cell_order_[static_cast<std::size_t>(i)];
    if (index == start_index || index == goal_index) continue;
    task.map.setOccupied(index % config_.width, index / config_.width, true);
    ++placed;
  }
}

GridTask TaskGenerator::generate(std::uint64_t seed) {
  Rng rng(deriveSeed(seed, 0x7A5C));
  constexpr int kMaxDraws = 10000;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const GridCell start{rng.uniformInt(0, config_.width - 1),
                         rng.uniformInt(0, config_.height - 1)};
    const GridCell goal{rng.uniformInt(0, config_.width - 1),
                        rng.uniformInt(0, config_.height - 1)};
    if (start == goal ||
        std::hypot(goal.x - start.x, goal.y - start.y) < config_.min_start_goal_distance)
      continue;
    GridTask task{GridMap(config_.width, config_.height), {}, {}};
    const int heading = config_.random_start_heading ? rng.uniformInt(0, grid::kHeadings - 1)
                                                     : grid::headingToward(start, goal);
    task.start = {start.x, start.y, heading};
    task.goal = goal;
    placeObstacles(task, rng);
    if (task.map.occupied(start) || task.map.occupied(goal)) continue;
    if (!reachability_.reachable(task.map, task.start, goal, config_.corner_cutting)) continue;
    return task;
  }
  throw Error("task generator '" + config_.kind + "': no solvable task in " +
              std::to_string(kMaxDraws) + " draws for seed " + std::to_string(seed));
}

}  // namespace qplan::plugins
