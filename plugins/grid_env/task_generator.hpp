#pragma once
// Task generation: a map, a start pose and a goal cell as a pure function of a
// seed (docs/paper-mapping.md §10). Every task is checked solvable under the motion model by a
// search over (x, y, heading) toward the goal (grid::MotionModelSearch::reachable) before it
// is returned.
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"
#include "structured_maps.hpp"

namespace qplan::plugins {

struct GridTask {
  GridMap map;
  GridPose start;
  GridCell goal;
};

/// The paper's "special" maps (paper §5): U-shaped traps whose opening faces the
/// robot and "—" walls across the start-goal line.
enum class SpecialShape { UTrap, Wall, Mixed };

struct SpecialMapConfig {
  std::vector<SpecialShape> shapes{SpecialShape::UTrap, SpecialShape::Wall, SpecialShape::Mixed};
  IntRange trap_width{3, 5};   // free cells inside the U, across the opening
  IntRange trap_depth{2, 4};   // length of the U's arms
  IntRange wall_length{5, 9};  // cells
};

/// The map kinds grid_env generates (`generator`).
inline const std::vector<std::string>& mapKinds() {
  static const std::vector<std::string> kinds{"empty", "sparse", "dense",     "special",
                                              "rooms", "maze",   "corridors", "mixed"};
  return kinds;
}

struct TaskGeneratorConfig {
  /// empty | sparse | dense | special | rooms | maze | corridors | mixed
  std::string kind = "empty";
  int width = 21;
  int height = 21;
  double min_start_goal_distance = 5.0;  // Euclidean, cells
  CornerCutting corner_cutting = CornerCutting::Allow;
  /// Paper §4.5 step 1: the first heading points at the goal. `random` draws
  /// one of the 8 headings instead (a training-distribution choice).
  bool random_start_heading = false;
  /// sparse and dense: the fraction of cells holding a single-cell obstacle.
  double obstacle_density = 0.0;
  SpecialMapConfig special;
  RoomsConfig rooms;
  MazeConfig maze;
  CorridorsConfig corridors;
  /// mixed: each draw picks one of these kinds uniformly (any kind but mixed;
  /// sparse and dense with their default densities).
  std::vector<std::string> mixed_kinds{"rooms", "maze", "corridors", "dense"};
  /// The motion model the reachability check searches with.
  ActionSet actions = ActionSet::Paper3;
};

/// Default obstacle density of a map kind (docs/paper-mapping.md §10 suggests 5-10% for
/// sparse and 15-25% for dense; these match the reference run of §14).
double defaultObstacleDensity(const std::string& kind);

/// The largest `obstacle_density` grid_env accepts: above it, random
/// single-cell obstacles wall the motion model's paths off on big maps, and
/// every draw of a task fails (docs/reliability.md, "Sizes that fit").
inline constexpr double kMaxObstacleDensity = 0.45;

/// Places the obstacles of one special map: `shape` centred on the start-goal
/// line. Exposed for tests; cells outside the map are skipped.
void placeSpecialObstacles(GridMap& map, GridCell start, GridCell goal, SpecialShape shape,
                           const SpecialMapConfig& config, Rng& rng);

class TaskGenerator {
 public:
  TaskGenerator() = default;
  /// Throws ConfigError on a config that cannot produce tasks.
  explicit TaskGenerator(TaskGeneratorConfig config);
  /// Throws Error if no solvable task is found within a bounded number of
  /// draws (a config that asks for the impossible, e.g. density 0.9).
  GridTask generate(std::uint64_t seed);
  const TaskGeneratorConfig& config() const { return config_; }

 private:
  void placeObstacles(const std::string& kind, GridTask& task, Rng& rng);
  /// One draw of a task of `kind`; false when it is unusable.
  bool drawTask(const std::string& kind, Rng& rng, GridTask& task);
  bool drawOnStructuredMap(const std::string& kind, Rng& rng, GridTask& task);

  TaskGeneratorConfig config_;
  grid::MotionModelSearch reachability_;
  std::vector<int> cell_order_;
  std::vector<GridCell> free_cells_;
};

}  // namespace qplan::plugins
