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

bool isStructured(const std::string& kind) {
  return kind == "rooms" || kind == "maze" || kind == "corridors";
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
  const auto& kinds = mapKinds();
  if (std::find(kinds.begin(), kinds.end(), config_.kind) == kinds.end())
    throw ConfigError("unknown map kind '" + config_.kind +
                      "' (expected empty, sparse, dense, special, rooms, maze, corridors or "
                      "mixed)");
  if (config_.kind == "mixed") {
    if (config_.mixed_kinds.empty()) throw ConfigError("mixed maps need at least one kind");
    for (const auto& kind : config_.mixed_kinds)
      if (kind == "mixed" || std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
        throw ConfigError("mixed: unknown map kind '" + kind +
                          "' (expected empty, sparse, dense, special, rooms, maze or corridors)");
  }
  if (isStructured(config_.kind) && (config_.width < 3 || config_.height < 3))
    throw ConfigError(config_.kind + " maps need at least 3x3 cells");
  if (config_.obstacle_density < 0.0 || config_.obstacle_density > 0.9)
    throw ConfigError("obstacle_density must be in [0, 0.9]");
  if (config_.kind == "special" && config_.special.shapes.empty())
    throw ConfigError("special maps need at least one shape");
}

void TaskGenerator::placeObstacles(const std::string& kind, GridTask& task, Rng& rng) {
  if (kind == "special") {
    const auto& shapes = config_.special.shapes;
    const SpecialShape shape = shapes[rng.uniformIndex(shapes.size())];
    placeSpecialObstacles(task.map, task.start.cell(), task.goal, shape, config_.special, rng);
    return;
  }
  const int cells = config_.width * config_.height;
  const double density =
      kind == config_.kind ? config_.obstacle_density : defaultObstacleDensity(kind);
  const int count = static_cast<int>(std::lround(density * cells));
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

bool TaskGenerator::drawTask(const std::string& kind, Rng& rng, GridTask& task) {
  if (isStructured(kind)) return drawOnStructuredMap(kind, rng, task);
  const GridCell start{rng.uniformInt(0, config_.width - 1), rng.uniformInt(0, config_.height - 1)};
  const GridCell goal{rng.uniformInt(0, config_.width - 1), rng.uniformInt(0, config_.height - 1)};
  if (start == goal ||
      std::hypot(goal.x - start.x, goal.y - start.y) < config_.min_start_goal_distance)
    return false;
  task = GridTask{GridMap(config_.width, config_.height), {}, {}};
  const int heading = config_.random_start_heading ? rng.uniformInt(0, grid::kHeadings - 1)
                                                   : grid::headingToward(start, goal);
  task.start = {start.x, start.y, heading};
  task.goal = goal;
  placeObstacles(kind, task, rng);
  if (task.map.occupied(start) || task.map.occupied(goal)) return false;
  return reachability_.reachable(task.map, task.start, goal, config_.corner_cutting,
                                 config_.actions);
}

bool TaskGenerator::drawOnStructuredMap(const std::string& kind, Rng& rng, GridTask& task) {
  task = GridTask{GridMap(config_.width, config_.height), {}, {}};
  if (kind == "rooms") buildRooms(task.map, config_.rooms, rng);
  if (kind == "maze") buildMaze(task.map, config_.maze, rng);
  if (kind == "corridors") buildCorridors(task.map, config_.corridors, rng);
  free_cells_.clear();
  for (int y = 0; y < config_.height; ++y)
    for (int x = 0; x < config_.width; ++x)
      if (!task.map.occupied(x, y)) free_cells_.push_back({x, y});
  if (free_cells_.size() < 2) return false;
  constexpr int kPairsPerMap = 20;
  for (int pair = 0; pair < kPairsPerMap; ++pair) {
    const GridCell start = free_cells_[rng.uniformIndex(free_cells_.size())];
    const GridCell goal = free_cells_[rng.uniformIndex(free_cells_.size())];
    if (start == goal ||
        std::hypot(goal.x - start.x, goal.y - start.y) < config_.min_start_goal_distance)
      continue;
    const int heading = config_.random_start_heading ? rng.uniformInt(0, grid::kHeadings - 1)
                                                     : grid::headingToward(start, goal);
    task.start = {start.x, start.y, heading};
    task.goal = goal;
    if (reachability_.reachable(task.map, task.start, goal, config_.corner_cutting,
                                config_.actions))
      return true;
  }
  return false;
}

GridTask TaskGenerator::generate(std::uint64_t seed) {
  Rng rng(deriveSeed(seed, 0x7A5C));
  constexpr int kMaxDraws = 10000;
  GridTask task;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const std::string& kind =
        config_.kind == "mixed" ? config_.mixed_kinds[rng.uniformIndex(config_.mixed_kinds.size())]
                                : config_.kind;
    if (drawTask(kind, rng, task)) return task;
  }
  throw Error("task generator '" + config_.kind + "': no solvable task in " +
              std::to_string(kMaxDraws) + " draws for seed " + std::to_string(seed));
}

}  // namespace qplan::plugins
