// ego_patch, the sensor of the recommended configs (ego_patch_sensor.hpp):
// sector3's five values, the heading-parity bit, and one-hot goal and
// occupancy patches in the robot's own frame. The patch cells are checked
// against the world for each of the 8 headings with an oracle built from the
// motion model's heading vectors (grid::kHeadingDx/Dy), not from the rotation
// the sensor uses: for heading h, patch cell (u, v) is the world offset
// u·dir(a) + v·dir(a + 2), a = h − h mod 2 (forward is +u on axis headings,
// the (+u, +v) diagonal on diagonal ones).
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "config_error.hpp"
#include "ego_patch_sensor.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/sector_sampler.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {
namespace {

constexpr int kFixed =
    6;  // d_left, d_front, d_right, goal_distance, goal_bearing, diagonal_heading

EgoPatchSensor makeSensor(Params p = Params("sensor")) {
  EgoPatchSensor s;
  s.configure(p);
  return s;
}

int cellsOf(int radius) {
  return (2 * radius + 1) * (2 * radius + 1) - 1;
}

/// The world offset of patch cell (u, v) for heading h (the oracle above).
GridCell worldOffset(int heading, int u, int v) {
  const int a = heading - heading % 2;
  const int b = (a + 2) % 8;
  return {u * grid::kHeadingDx[a] + v * grid::kHeadingDx[b],
          u * grid::kHeadingDy[a] + v * grid::kHeadingDy[b]};
}

/// Patch index of (u, v): row-major over v = -r..r, u = -r..r, the centre left out.
int patchIndex(int radius, int u, int v) {
  const int side = 2 * radius + 1;
  const int flat = (v + radius) * side + (u + radius);
  const int centre = radius * side + radius;
  return flat < centre ? flat : flat - 1;
}

Eigen::VectorXd measure(const EgoPatchSensor& sensor, const GridMap& map, const GridPose& pose,
                        GridCell goal) {
  const grid::GridWorld world(map);
  Eigen::VectorXd out = Eigen::VectorXd::Constant(sensor.spec().features.dim(), -7.0);
  sensor.measure(world, grid::toWorld(map, pose), map.cellCentre(goal), out);
  return out;
}

GridMap randomMap(Rng& rng, int width, int height, double density) {
  GridMap map(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) map.setOccupied(x, y, rng.bernoulli(density));
  return map;
}

class EgoPatchAllHeadings : public ::testing::TestWithParam<int> {};

TEST_P(EgoPatchAllHeadings, PatchCellsMatchTheWorld) {
  const int heading = GetParam();
  const int r = 3;
  const EgoPatchSensor sensor = makeSensor();
  const int cells = cellsOf(r);
  const grid::SectorSampler sampler(3);
  Rng rng(100 + static_cast<std::uint64_t>(heading));
  int occupied_seen = 0, goals_in_patch = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const GridMap map = randomMap(rng, 12, 10, 0.3);
    const grid::GridWorld world(map);
    // Poses on the border too: off-map cells count as occupied.
    const GridPose pose{rng.uniformInt(0, 11), rng.uniformInt(0, 9), heading};
    const GridCell goal{pose.x + rng.uniformInt(-4, 4), pose.y + rng.uniformInt(-4, 4)};
    const Eigen::VectorXd v = measure(sensor, map, pose, goal);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " pose (" << pose.x << "," << pose.y
                                      << ") goal (" << goal.x << "," << goal.y << ")");

    // The sector values are grid::SectorSampler's; the goal's distance and bearing sector3's.
    const Pose2D p = grid::toWorld(map, pose);
    const auto d = sampler.readings(world, {p.x, p.y}, p.yaw, 1.0);
    EXPECT_EQ(v(0), d[0]);
    EXPECT_EQ(v(1), d[1]);
    EXPECT_EQ(v(2), d[2]);
    const Eigen::Vector2d to_goal = map.cellCentre(goal) - Eigen::Vector2d(p.x, p.y);
    EXPECT_DOUBLE_EQ(v(3), to_goal.norm());
    EXPECT_DOUBLE_EQ(v(4), to_goal.squaredNorm() > 0.0
                               ? grid::relativeBearing(p.yaw, to_goal.x(), to_goal.y())
                               : 0.0);
    EXPECT_EQ(v(5), heading % 2);

    int goal_bits = 0;
    for (int pv = -r; pv <= r; ++pv)
      for (int pu = -r; pu <= r; ++pu) {
        if (pu == 0 && pv == 0) continue;
        const int i = patchIndex(r, pu, pv);
        const GridCell off = worldOffset(heading, pu, pv);
        const GridCell cell{pose.x + off.x, pose.y + off.y};
        const bool occupied = map.occupied(cell);
        occupied_seen += occupied;
        EXPECT_EQ(v(kFixed + cells + i), occupied ? 1.0 : 0.0)
            << "occupancy cell (u, v) = (" << pu << "," << pv << ")";
        const bool is_goal = cell.x == goal.x && cell.y == goal.y;
        EXPECT_EQ(v(kFixed + i), is_goal ? 1.0 : 0.0)
            << "goal cell (u, v) = (" << pu << "," << pv << ")";
        goal_bits += is_goal;
      }
    goals_in_patch += goal_bits;
    // Outside the patch, or on the robot's own cell, the goal lights nothing.
    EXPECT_EQ(v.segment(kFixed, cells).sum(), goal_bits);
  }
  EXPECT_GT(occupied_seen, 200);  // the maps and borders exercise the patch
  EXPECT_GT(goals_in_patch, 10);
}

TEST_P(EgoPatchAllHeadings, ForwardLeftRightAndBehindAreTheFramesAxes) {
  // Forward, left, right and behind of heading h in world terms (the motion
  // model's directions h, h + 2, h − 2, h + 4) are, in the patch, (1, 0),
  // (0, 1), (0, −1), (−1, 0) on axis headings and (1, 1), (−1, 1), (1, −1),
  // (−1, −1) on diagonal ones.
  const int heading = GetParam();
  const bool diagonal = heading % 2 == 1;
  struct Direction {
    int turn;  // world direction heading + turn
    int u, v;
  };
  const Direction directions[] = {
      {0, 1, diagonal ? 1 : 0},
      {2, diagonal ? -1 : 0, 1},
      {6, diagonal ? 1 : 0, -1},
      {4, -1, diagonal ? -1 : 0},
  };
  const int r = 2;
  Params params("sensor");
  params.set("patch_radius", r);
  const EgoPatchSensor sensor = makeSensor(params);
  const int cells = cellsOf(r);
  const GridPose pose{5, 5, heading};
  for (const Direction& dir : directions) {
    const int h = (heading + dir.turn) % 8;
    const GridCell cell{pose.x + grid::kHeadingDx[h], pose.y + grid::kHeadingDy[h]};
    SCOPED_TRACE(::testing::Message() << "direction heading+" << dir.turn);
    GridMap map(11, 11);
    map.setOccupied(cell.x, cell.y, true);
    const Eigen::VectorXd v = measure(sensor, map, pose, cell);
    const int i = patchIndex(r, dir.u, dir.v);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(cells);
    expected(i) = 1.0;
    EXPECT_EQ(v.segment(kFixed, cells), expected) << "goal patch";
    EXPECT_EQ(v.segment(kFixed + cells, cells), expected) << "occupancy patch";
  }
}

TEST_P(EgoPatchAllHeadings, ReadingsStayWithinTheDeclaredBounds) {
  const int heading = GetParam();
  Rng rng(7 + static_cast<std::uint64_t>(heading));
  for (const int radius : {1, 3, 8}) {
    Params params("sensor");
    params.set("patch_radius", radius);
    const EgoPatchSensor sensor = makeSensor(params);
    const BoxSpace& bounds = sensor.spec().features;
    for (int trial = 0; trial < 30; ++trial) {
      // 20x20: every goal is within goal_distance_max (30) of every cell.
      const GridMap map = randomMap(rng, 20, 20, 0.25);
      const GridPose pose{rng.uniformInt(0, 19), rng.uniformInt(0, 19), heading};
      const GridCell goal{rng.uniformInt(0, 19), rng.uniformInt(0, 19)};
      const Eigen::VectorXd v = measure(sensor, map, pose, goal);
      for (Eigen::Index k = 0; k < v.size(); ++k) {
        EXPECT_GE(v(k), bounds.low(k)) << bounds.names[static_cast<std::size_t>(k)];
        EXPECT_LE(v(k), bounds.high(k)) << bounds.names[static_cast<std::size_t>(k)];
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Headings, EgoPatchAllHeadings, ::testing::Range(0, 8),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return "h" + std::to_string(p.param);
                         });

TEST(EgoPatchSensor, SpecRolesAndBounds) {
  const SensorSpec spec = makeSensor().spec();
  const int cells = cellsOf(3);
  ASSERT_EQ(spec.features.dim(), kFixed + 2 * cells);
  const std::vector<std::string> fixed{"d_left",        "d_front",      "d_right",
                                       "goal_distance", "goal_bearing", "diagonal_heading"};
  for (int k = 0; k < kFixed; ++k) EXPECT_EQ(spec.features.names[k], fixed[k]);
  EXPECT_EQ(spec.features.names[kFixed], "goal_patch_0");
  EXPECT_EQ(spec.features.names[kFixed + cells - 1], "goal_patch_" + std::to_string(cells - 1));
  EXPECT_EQ(spec.features.names[kFixed + cells], "occupied_patch_0");
  EXPECT_EQ(spec.features.names.back(), "occupied_patch_" + std::to_string(cells - 1));
  Eigen::VectorXd low = Eigen::VectorXd::Zero(kFixed + 2 * cells);
  Eigen::VectorXd high = Eigen::VectorXd::Ones(kFixed + 2 * cells);
  low(4) = -M_PI;
  high.head(5) << 3, 3, 3, 30, M_PI;
  EXPECT_EQ(spec.features.low, low);
  EXPECT_EQ(spec.features.high, high);
  EXPECT_DOUBLE_EQ(spec.obstacle_range, 3.0);
  // sector3's roles on sector3's five values; the patches and the parity bit have none.
  const std::pair<const char*, std::vector<int>> roles[] = {
      {feature_role::kObstacleDistance, {0, 1, 2}},
      {feature_role::kBlockedAction, {0, 1, 2}},
      {feature_role::kGoalDistance, {3}},
      {feature_role::kGoalBearing, {4}},
  };
  for (const auto& [role, features] : roles)
    EXPECT_EQ(spec.featuresWithRole(role), features) << role;
  EXPECT_EQ(spec.roles.size(), std::size(roles));
}

TEST(EgoPatchSensor, SpecFollowsParams) {
  Params p("sensor");
  p.set("range", 2)
      .set("patch_radius", 1)
      .set("occupancy_patch", false)
      .set("goal_distance_max", 9.5);
  const EgoPatchSensor sensor = makeSensor(p);
  const SensorSpec spec = sensor.spec();
  ASSERT_EQ(spec.features.dim(), kFixed + cellsOf(1));
  EXPECT_EQ(spec.features.names.back(), "goal_patch_7");
  Eigen::VectorXd high = Eigen::VectorXd::Ones(kFixed + cellsOf(1));
  high.head(5) << 2, 2, 2, 9.5, M_PI;
  EXPECT_EQ(spec.features.high, high);
  EXPECT_DOUBLE_EQ(spec.obstacle_range, 2.0);
  EXPECT_EQ(spec.featuresWithRole(feature_role::kObstacleDistance), (std::vector<int>{0, 1, 2}));
  // Defaults are written back into the params (the config as used).
  Params q("sensor");
  makeSensor(q);
  EXPECT_EQ(q.getInt("range"), 3);
  EXPECT_EQ(q.getInt("patch_radius"), 3);
  EXPECT_TRUE(q.getBool("occupancy_patch"));
  EXPECT_DOUBLE_EQ(q.getDouble("goal_distance_max"), 30.0);
}

TEST(EgoPatchSensor, MeasuresInCellsOnAScaledShiftedMap) {
  // Resolution 0.5, origin (−2, 1): an obstacle one cell ahead is one step away,
  // the goal 3 cells ahead is 3 steps away and lights patch cell (3, 0).
  const EgoPatchSensor sensor = makeSensor();
  GridMap map(11, 11, 0.5, Eigen::Vector2d(-2.0, 1.0));
  map.setOccupied(6, 5, true);
  const Eigen::VectorXd v = measure(sensor, map, {5, 5, 0}, {8, 5});
  EXPECT_EQ(v(1), 1.0);
  EXPECT_NEAR(v(3), 3.0, 1e-12);
  EXPECT_EQ(v(kFixed + patchIndex(3, 3, 0)), 1.0);
  EXPECT_EQ(v(kFixed + cellsOf(3) + patchIndex(3, 1, 0)), 1.0);
}

TEST(EgoPatchSensor, GoalOnTheRobotsCellLightsNothing) {
  const EgoPatchSensor sensor = makeSensor();
  const Eigen::VectorXd v = measure(sensor, GridMap(11, 11), {5, 5, 3}, {5, 5});
  EXPECT_EQ(v(3), 0.0);
  EXPECT_EQ(v(4), 0.0);
  EXPECT_EQ(v.segment(kFixed, cellsOf(3)).sum(), 0.0);
}

TEST(EgoPatchSensor, YawOffTheLatticeIsRejected) {
  const EgoPatchSensor sensor = makeSensor();
  const GridMap map(11, 11);
  const grid::GridWorld world(map);
  Eigen::VectorXd out(sensor.spec().features.dim());
  try {
    sensor.measure(world, {5.5, 5.5, 0.3}, {8.5, 5.5}, out);
    ADD_FAILURE() << "no Error for yaw 0.3";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("multiple of 45 degrees"), std::string::npos) << e.what();
  }
  // A multiple of 45° outside [0, 2π) is a lattice heading: −45° is heading 7.
  sensor.measure(world, {5.5, 5.5, -M_PI / 4}, {8.5, 5.5}, out);
  EXPECT_EQ(out(5), 1.0);
}

void expectConfigError(Params p, const std::string& key) {
  test::expectConfigErrorNaming<EgoPatchSensor>(std::move(p), key);
}

TEST(EgoPatchSensor, ConfigureRejectsBadParams) {
  expectConfigError(Params("t").set("range", 0), "range");
  expectConfigError(Params("t").set("range", 17), "range");
  expectConfigError(Params("t").set("patch_radius", 0), "patch_radius");
  expectConfigError(Params("t").set("patch_radius", 9), "patch_radius");
  expectConfigError(Params("t").set("goal_distance_max", 0.0), "goal_distance_max");
  expectConfigError(Params("t").set("occupancy_patch", "yes please"), "occupancy_patch");
}

}  // namespace
}  // namespace qplan::plugins
