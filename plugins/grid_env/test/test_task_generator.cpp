// Map generators (docs/paper-mapping.md §10): sparse, dense and special tasks are
// deterministic by seed, solvable under the motion model, and shaped as
// configured.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "grid_env.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "sector_sensor.hpp"
#include "task_generator.hpp"

namespace qplan::plugins {
namespace {

TaskGeneratorConfig kindConfig(const std::string& kind) {
  TaskGeneratorConfig c;
  c.kind = kind;
  c.obstacle_density = defaultObstacleDensity(kind);
  if (kind == "special") c.min_start_goal_distance = 10.0;
  return c;
}

std::string describe(const GridTask& t) {
  std::string s;
  const auto rows = t.map.toRows();
  for (int y = t.map.height() - 1; y >= 0; --y) {
    std::string row = rows[static_cast<std::size_t>(y)];
    if (t.start.y == y) row[static_cast<std::size_t>(t.start.x)] = 'S';
    if (t.goal.y == y) row[static_cast<std::size_t>(t.goal.x)] = 'G';
    s += row + "\n";
  }
  return s;
}

class EveryKind : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryKind, DeterministicSolvableAndVaried) {
  TaskGenerator generator(kindConfig(GetParam()));
  TaskGenerator twin(kindConfig(GetParam()));
  std::set<std::vector<std::string>> distinct_maps;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const GridTask a = generator.generate(seed);
    const GridTask b = twin.generate(seed);
    ASSERT_EQ(a.map.toRows(), b.map.toRows()) << "seed " << seed;
    ASSERT_EQ(a.start, b.start);
    ASSERT_EQ(a.goal, b.goal);
    EXPECT_FALSE(a.map.occupied(a.start.cell())) << describe(a);
    EXPECT_FALSE(a.map.occupied(a.goal)) << describe(a);
    EXPECT_FALSE(a.start.cell() == a.goal);
    EXPECT_GE(std::hypot(a.goal.x - a.start.x, a.goal.y - a.start.y),
              generator.config().min_start_goal_distance);
    // An independent solvability check: Dijkstra over (x, y, h).
    EXPECT_TRUE(grid::motionModelOptimum(a.map, a.start, a.goal, CornerCutting::Allow).has_value())
        << describe(a);
    distinct_maps.insert(a.map.toRows());
  }
  if (GetParam() != "empty") {
    EXPECT_GT(distinct_maps.size(), 190u);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, EveryKind,
                         ::testing::Values("empty", "sparse", "dense", "special"));

TEST(TaskGenerator, DensityIsTheFractionOfObstacleCells) {
  for (const std::string kind : {"sparse", "dense"}) {
    TaskGenerator generator(kindConfig(kind));
    const int expected = static_cast<int>(std::lround(defaultObstacleDensity(kind) * 21 * 21));
    for (std::uint64_t seed = 0; seed < 20; ++seed)
      EXPECT_EQ(generator.generate(seed).map.occupiedCount(), expected) << kind;
  }
  EXPECT_EQ(kindConfig("sparse").obstacle_density, 0.07);
  EXPECT_EQ(kindConfig("dense").obstacle_density, 0.20);
}

TEST(TaskGenerator, ImpossibleDensityFailsClearlyInsteadOfLooping) {
  TaskGeneratorConfig c = kindConfig("dense");
  c.obstacle_density = 0.9;
  c.min_start_goal_distance = 25.0;  // corner to corner through a 90% wall
  TaskGenerator generator(c);
  try {
    generator.generate(1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no solvable task"), std::string::npos) << e.what();
  }
}

TEST(TaskGenerator, RejectsBadConfig) {
  TaskGeneratorConfig c = kindConfig("sparse");
  c.kind = "castle";  // maze is a kind of its own
  EXPECT_THROW(TaskGenerator{c}, ConfigError);
  c = kindConfig("sparse");
  c.obstacle_density = -0.1;
  EXPECT_THROW(TaskGenerator{c}, ConfigError);
  c = kindConfig("special");
  c.special.shapes.clear();
  EXPECT_THROW(TaskGenerator{c}, ConfigError);
}

// The U's closed side faces the goal: walking from the start toward the goal
// along the dominant axis enters the opening before meeting the back wall.
TEST(SpecialMaps, UTrapOpensTowardTheStart) {
  SpecialMapConfig c;
  c.trap_width = {3, 3};
  c.trap_depth = {3, 3};
  GridMap map(21, 21);
  Rng rng(5);
  placeSpecialObstacles(map, {2, 10}, {18, 10}, SpecialShape::UTrap, c, rng);
  // 5 back-wall cells + 2 arms of 3.
  EXPECT_EQ(map.occupiedCount(), 11);
  int back_x = -1;
  for (int x = 2; x <= 18; ++x)
    if (map.occupied(x, 10)) {
      back_x = x;
      break;
    }
  ASSERT_GT(back_x, 2);
  for (int dy = -2; dy <= 2; ++dy) EXPECT_TRUE(map.occupied(back_x, 10 + dy)) << dy;
  for (int j = 1; j <= 3; ++j) {
    EXPECT_TRUE(map.occupied(back_x - j, 8));
    EXPECT_TRUE(map.occupied(back_x - j, 12));
    EXPECT_FALSE(map.occupied(back_x - j, 10));  // the opening
  }
}

TEST(SpecialMaps, WallCrossesTheStartGoalLine) {
  SpecialMapConfig c;
  c.wall_length = {7, 7};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    GridMap map(21, 21);
    Rng rng(seed);
    placeSpecialObstacles(map, {10, 1}, {10, 19}, SpecialShape::Wall, c, rng);
    EXPECT_EQ(map.occupiedCount(), 7);
    int on_line = 0;
    for (int y = 2; y < 19; ++y) on_line += map.occupied(10, y) ? 1 : 0;
    EXPECT_EQ(on_line, 1) << "seed " << seed;
  }
}

TEST(SpecialMaps, ShapesCanBeRestricted) {
  TaskGeneratorConfig c = kindConfig("special");
  c.special.shapes = {SpecialShape::Wall};
  c.special.wall_length = {5, 5};
  TaskGenerator generator(c);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const GridTask t = generator.generate(seed);
    EXPECT_LE(t.map.occupiedCount(), 5);  // a wall can hang over the border
    EXPECT_GE(t.map.occupiedCount(), 1);
  }
}

// The environment reads generator keys with defaults and names bad ones.
TEST(GridEnvGenerators, ConfigKeys) {
  auto make = [](const std::string& yaml_override_key, const std::string& value,
                 const std::string& kind) {
    Params env("env");
    env.applyOverride("generator=" + kind);
    if (!yaml_override_key.empty()) env.applyOverride(yaml_override_key + "=" + value);
    auto sensor = std::make_unique<SectorSensor>();
    Params sp("sensor");
    sensor->configure(sp);
    GridEnv e;
    e.configure(env, adoptInProcess<Sensor>(std::move(sensor)));
    return env;
  };
  Params sparse = make("", "", "sparse");
  EXPECT_EQ(sparse.getDouble("obstacle_density"), 0.07);
  Params special = make("special.shapes", "[wall]", "special");
  EXPECT_NO_THROW(make("special.trap_width", "[3,7]", "special"));
  try {
    make("special.shapes", "[spiral]", "special");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("special.shapes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make("special.trap_width", "[5,3]", "special"), ConfigError);
  EXPECT_THROW(make("obstacle_density", "0.95", "dense"), ConfigError);
  EXPECT_THROW(make("", "", "spiral"), ConfigError);
}

}  // namespace
}  // namespace qplan::plugins
