// Structured map kinds (rooms, maze, corridors, mixed) and turning in place
// (environment key `actions: paper3_plus_spin`): tasks are deterministic by
// seed, solvable (checked here by an independent breadth-first search over
// the free cells), shaped as configured, at sizes 21..64; grid_env trains the
// five actions and charges spin_cost for a turn in place.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "grid_env.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "sector_sensor.hpp"
#include "structured_maps.hpp"
#include "task_generator.hpp"

namespace qplan::plugins {
namespace {

/// Whether goal is reachable from start by 8-connected steps that move like
/// a circle robot (no corner cutting): an independent BFS over cells.
bool cellsConnected(const GridMap& map, GridCell start, GridCell goal) {
  std::vector<char> seen(static_cast<std::size_t>(map.width() * map.height()), 0);
  std::queue<GridCell> open;
  open.push(start);
  seen[static_cast<std::size_t>(start.y * map.width() + start.x)] = 1;
  while (!open.empty()) {
    const GridCell c = open.front();
    open.pop();
    if (c == goal) return true;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x + dx, y = c.y + dy;
        if ((dx == 0 && dy == 0) || map.occupied(x, y)) continue;
        if (dx != 0 && dy != 0 && (map.occupied(c.x + dx, c.y) || map.occupied(c.x, c.y + dy)))
          continue;
        auto& s = seen[static_cast<std::size_t>(y * map.width() + x)];
        if (s) continue;
        s = 1;
        open.push({x, y});
      }
  }
  return false;
}

/// Free cells split into 4-connected components: their count.
int freeComponents(const GridMap& map) {
  std::vector<char> seen(static_cast<std::size_t>(map.width() * map.height()), 0);
  int components = 0;
  for (int y0 = 0; y0 < map.height(); ++y0)
    for (int x0 = 0; x0 < map.width(); ++x0) {
      if (map.occupied(x0, y0) || seen[static_cast<std::size_t>(y0 * map.width() + x0)]) continue;
      ++components;
      std::queue<GridCell> open;
      open.push({x0, y0});
      seen[static_cast<std::size_t>(y0 * map.width() + x0)] = 1;
      while (!open.empty()) {
        const GridCell c = open.front();
        open.pop();
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int x = c.x + dx[k], y = c.y + dy[k];
          if (map.occupied(x, y) || seen[static_cast<std::size_t>(y * map.width() + x)]) continue;
          seen[static_cast<std::size_t>(y * map.width() + x)] = 1;
          open.push({x, y});
        }
      }
    }
  return components;
}

TaskGeneratorConfig structured(const std::string& kind, int size) {
  TaskGeneratorConfig c;
  c.kind = kind;
  c.width = c.height = size;
  c.corner_cutting = CornerCutting::Forbid;
  c.actions = ActionSet::Paper3PlusSpin;
  return c;
}

struct KindAndSize {
  std::string kind;
  int size;
};

class StructuredKinds : public ::testing::TestWithParam<KindAndSize> {};

TEST_P(StructuredKinds, DeterministicSolvableConnectedAndVaried) {
  const auto [kind, size] = GetParam();
  TaskGenerator generator(structured(kind, size));
  TaskGenerator twin(structured(kind, size));
  std::set<std::vector<std::string>> maps;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const GridTask a = generator.generate(seed);
    const GridTask b = twin.generate(seed);
    ASSERT_EQ(a.map.toRows(), b.map.toRows()) << kind << " seed " << seed;
    ASSERT_EQ(a.start, b.start);
    ASSERT_EQ(a.goal, b.goal);
    ASSERT_EQ(a.map.width(), size);
    EXPECT_FALSE(a.map.occupied(a.start.cell()));
    EXPECT_FALSE(a.map.occupied(a.goal));
    EXPECT_GE(std::hypot(a.goal.x - a.start.x, a.goal.y - a.start.y),
              generator.config().min_start_goal_distance);
    EXPECT_TRUE(cellsConnected(a.map, a.start.cell(), a.goal)) << kind << " seed " << seed;
    // Every free cell of a structured map is connected to every other.
    if (kind != "mixed") {
      EXPECT_EQ(freeComponents(a.map), 1) << kind << " seed " << seed;
    }
    // Walls: a structured map is neither empty nor full.
    EXPECT_GT(a.map.occupiedCount(), size);
    EXPECT_LT(a.map.occupiedCount(), size * size - size);
    maps.insert(a.map.toRows());
  }
  EXPECT_GE(maps.size(), 50u) << kind;
}

INSTANTIATE_TEST_SUITE_P(Sizes, StructuredKinds,
                         ::testing::Values(KindAndSize{"rooms", 21}, KindAndSize{"rooms", 64},
                                           KindAndSize{"maze", 21}, KindAndSize{"maze", 64},
                                           KindAndSize{"corridors", 21},
                                           KindAndSize{"corridors", 64}, KindAndSize{"mixed", 32}),
                         [](const ::testing::TestParamInfo<KindAndSize>& p) {
                           return p.param.kind + std::to_string(p.param.size);
                         });

TEST(Rooms, WallsSpanTheMapAndRoomsHaveTheConfiguredSize) {
  RoomsConfig config;
  config.room_size = {3, 3};
  config.door_width = {1, 1};
  config.extra_door_probability = 0.0;
  GridMap map(31, 31);
  Rng rng(5);
  buildRooms(map, config, rng);
  // Rooms of 3 cells between 1-cell walls: walls at 3, 7, ..., 27.
  for (int wall = 3; wall < 31; wall += 4) {
    int free_in_column = 0, free_in_row = 0;
    for (int k = 0; k < 31; ++k) {
      free_in_column += map.occupied(wall, k) ? 0 : 1;
      free_in_row += map.occupied(k, wall) ? 0 : 1;
    }
    // 8 rooms along the wall, one door per spanning-tree edge at most.
    EXPECT_GE(free_in_column, 1) << wall;
    EXPECT_LE(free_in_column, 8) << wall;
    EXPECT_GE(free_in_row, 1) << wall;
    EXPECT_LE(free_in_row, 8) << wall;
  }
  EXPECT_FALSE(map.occupied(1, 1));
  EXPECT_EQ(freeComponents(map), 1);
  // A spanning tree of 64 rooms: exactly 63 doors of one cell.
  int wall_cells_free = 0;
  for (int y = 0; y < 31; ++y)
    for (int x = 0; x < 31; ++x)
      if (!map.occupied(x, y) && (x % 4 == 3 || y % 4 == 3)) ++wall_cells_free;
  EXPECT_EQ(wall_cells_free, 63);
}

TEST(Maze, PassagesHaveTheConfiguredWidthAndFormATree) {
  MazeConfig config;
  config.corridor_width = {2, 2};
  config.loop_probability = 0.0;
  GridMap map(32, 32);
  Rng rng(3);
  buildMaze(map, config, rng);
  // MovingAI's maze-32-32-2 layout: 10x10 passage cells of 2x2, walls of 1.
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      for (int d = 0; d < 4; ++d) EXPECT_FALSE(map.occupied(1 + 3 * i + d % 2, 1 + 3 * j + d / 2));
  for (int k = 0; k < 32; ++k) {
    EXPECT_TRUE(map.occupied(0, k));
    EXPECT_TRUE(map.occupied(k, 0));
    EXPECT_TRUE(map.occupied(31, k));
  }
  EXPECT_EQ(freeComponents(map), 1);
  // A perfect maze of 100 cells opens 99 walls of 2 cells each.
  int free_cells = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) free_cells += map.occupied(x, y) ? 0 : 1;
  EXPECT_EQ(free_cells, 100 * 4 + 99 * 2);
}

TEST(Corridors, FreeCellsFormOneNetwork) {
  CorridorsConfig config;
  GridMap map(40, 40);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    Rng rng(seed);
    buildCorridors(map, config, rng);
    EXPECT_EQ(freeComponents(map), 1) << seed;
  }
}

TEST(TaskGenerator, ThreeActionTasksOnStructuredMapsAreThreeActionReachable) {
  TaskGeneratorConfig c = structured("rooms", 32);
  c.actions = ActionSet::Paper3;
  TaskGenerator generator(c);
  grid::MotionModelSearch search;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const GridTask t = generator.generate(seed);
    EXPECT_TRUE(search.reachable(t.map, t.start, t.goal, CornerCutting::Forbid, ActionSet::Paper3));
  }
}

TEST(TaskGenerator, RejectsAnUnknownMixedKind) {
  TaskGeneratorConfig c = structured("mixed", 32);
  c.mixed_kinds = {"rooms", "castles"};
  EXPECT_THROW(TaskGenerator{c}, ConfigError);
  c.mixed_kinds = {"mixed"};
  EXPECT_THROW(TaskGenerator{c}, ConfigError);
}

PluginPtr<Sensor> sector() {
  auto s = adoptInProcess<Sensor>(std::make_unique<SectorSensor>());
  Params p("sensor");
  s->configure(p);
  return s;
}

std::unique_ptr<GridEnv> makeEnv(const std::string& yaml) {
  auto env = std::make_unique<GridEnv>();
  Params p = parseConfig(yaml, "env");
  env->configure(p, sector());
  return env;
}

TEST(GridEnvSpin, FiveActionsThatTurnInPlaceAtSpinCost) {
  auto env = makeEnv(
      "{generator: rooms, width: 24, height: 24, actions: paper3_plus_spin, corner_cutting: "
      "forbid, mask: motion_valid, reward: {length_cost: 1.0, spin_cost: 0.25, eta: 1.0e9}}");
  const DiscreteSpace actions = env->actionSpace();
  ASSERT_EQ(actions.n, 5);
  EXPECT_EQ(actions.names[3], "spin_left");
  EXPECT_EQ(actions.names[4], "spin_right");
  const ResetResult r = env->reset(7, {});
  EXPECT_TRUE(r.mask.allowed(grid::kSpinLeftAction));
  EXPECT_TRUE(r.mask.allowed(grid::kSpinRightAction));
  const GridPose before = env->gridEpisode().poses.back();
  const StepResult s = env->step(grid::kSpinLeftAction);
  const GridPose after = env->gridEpisode().poses.back();
  EXPECT_EQ(after.cell(), before.cell());
  EXPECT_EQ(after.heading, grid::wrapHeading(before.heading + 2));
  EXPECT_EQ(s.outcome, Outcome::Running);
  // The goal distance does not change in place (obstacle term off): only the spin cost.
  EXPECT_NEAR(s.reward, -0.25, 1e-6);
  env->step(grid::kSpinRightAction);
  EXPECT_EQ(env->gridEpisode().poses.back(), before);
  EXPECT_EQ(env->gridEpisode().action_set, ActionSet::Paper3PlusSpin);
  EXPECT_THROW(env->step(5), std::out_of_range);
}

TEST(GridEnvSpin, OptimumUsesTheSpinActions) {
  // A corridor that ends in a 1-cell door on its side: three actions cannot
  // take the door from the corridor, turning in place can.
  auto env = makeEnv(
      "{generator: rooms, width: 32, height: 32, actions: paper3_plus_spin, corner_cutting: "
      "forbid, mask: motion_valid}");
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    env->reset(seed, {});
    const GridEpisode& e = env->gridEpisode();
    const auto spin = grid::motionModelOptimalLength(e.map, e.start, e.goal, CornerCutting::Forbid,
                                                     ActionSet::Paper3PlusSpin);
    ASSERT_TRUE(spin.has_value());
    const EpisodeMetrics m = env->episodeMetrics(true);
    EXPECT_EQ(m.optimal_length, *spin);
    const auto three = grid::motionModelOptimalLength(e.map, e.start, e.goal, CornerCutting::Forbid,
                                                      ActionSet::Paper3);
    if (three) {
      EXPECT_LE(*spin, *three + 1e-12);
    }
  }
}

TEST(GridEnvSpin, ThreeActionConfigIsUnchangedAndDeadEndIsRefusedWithSpin) {
  auto env = makeEnv("{generator: sparse}");
  EXPECT_EQ(env->actionSpace().n, 3);
  try {
    makeEnv("{actions: paper3_plus_spin, mask: [sensor_rule, dead_end]}");
    FAIL() << "dead_end with spin accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mask"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dead_end"), std::string::npos) << e.what();
  }
  try {
    makeEnv("{actions: paper4}");
    FAIL() << "unknown action set accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("actions"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qplan::plugins
