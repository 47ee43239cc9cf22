// The paper's three-sector sensor (docs/paper-mapping.md §2). Sectors in the robot frame
// (forward = 90°): left [110°,160°], front [70°,110°), right [20°,70°). In
// world terms, for heading angle φ a cell at absolute angle α is in
//   left  when α − φ ∈ [20°, 70°],  front when α − φ ∈ [−20°, 20°),
//   right when α − φ ∈ [−70°, −20°).
// Distances are Chebyshev steps; 0 means nothing within range 3. The sector
// rule and sample lists themselves: tests/grid/test_sector_sampler.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "config_error.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/normalize.hpp"
#include "qplan/params.hpp"
#include "sector_sensor.hpp"

namespace qplan::plugins {
namespace {

using Reading = std::array<int, 3>;

// ---------------------------------------------------------------------------
// Readings through SectorSensor::measure
// ---------------------------------------------------------------------------

SectorSensor makeSensor(Params p = Params("test")) {
  SectorSensor s;
  s.configure(p);
  return s;
}

Eigen::VectorXd measure(const SectorSensor& sensor, const GridMap& map, const GridPose& pose,
                        GridCell goal) {
  grid::GridWorld world(map);
  Eigen::VectorXd out(sensor.spec().features.dim());
  sensor.measure(world, grid::toWorld(map, pose), map.cellCentre(goal), out);
  return out;
}

Reading readingOf(const Eigen::VectorXd& v) {
  return {static_cast<int>(v(0)), static_cast<int>(v(1)), static_cast<int>(v(2))};
}

struct ObstacleCase {
  int dx, dy;
  Reading expected;  // (d_left, d_front, d_right)
};

// Hand-worked for heading 0 (east). Angles α = atan2(dy, dx).
const ObstacleCase kAxisCases[] = {
    {1, 1, {1, 0, 0}},   // 45°: a1's target, left at 1 step
    {1, 0, {0, 1, 0}},   // 0°: a2's target
    {1, -1, {0, 0, 1}},  // −45°: a3's target
    {2, 1, {2, 0, 0}},   // 26.6°: left, 2 steps
    {1, 2, {2, 0, 0}},   // 63.4°: left, 2 steps
    {2, 0, {0, 2, 0}},   // 0°, 2 steps
    {3, 1, {0, 3, 0}},   // 18.4°: front, 3 steps
    {3, -1, {0, 3, 0}},  // −18.4°: front, 3 steps
    {2, -1, {0, 0, 2}},  // −26.6°: right, 2 steps
    {3, 3, {3, 0, 0}},   // 45°, 3 steps
    {3, -2, {0, 0, 3}},  // −33.7°: right, 3 steps
    {2, -3, {0, 0, 3}},  // −56.3°: right, 3 steps
    {4, 0, {0, 0, 0}},   // out of range
    {1, 3, {0, 0, 0}},   // 71.6°: in no sector
    {0, 1, {0, 0, 0}},   // 90°: directly beside, unseen
    {-1, 0, {0, 0, 0}},  // behind
    {0, -2, {0, 0, 0}},  // −90°
};

// Hand-worked for heading 1 (north-east, 45°).
const ObstacleCase kDiagonalCases[] = {
    {0, 1, {1, 0, 0}},    // 90°, α−φ = 45°: a1's target (heading 2)
    {1, 1, {0, 1, 0}},    // a2's target
    {1, 0, {0, 0, 1}},    // a3's target (heading 0)
    {2, 1, {0, 2, 0}},    // 26.6°, α−φ = −18.4°: front
    {1, 2, {0, 2, 0}},    // 63.4°, α−φ = 18.4°: front
    {0, 2, {2, 0, 0}},    // left, 2 steps
    {3, 2, {0, 3, 0}},    // 33.7°: front, 3 steps
    {-1, 3, {3, 0, 0}},   // 108.4°, α−φ = 63.4°: left, 3 steps
    {1, 3, {3, 0, 0}},    // 71.6°, α−φ = 26.6°: left, 3 steps
    {3, 1, {0, 0, 3}},    // 18.4°, α−φ = −26.6°: right, 3 steps
    {3, -1, {0, 0, 3}},   // −18.4°, α−φ = −63.4°: right, 3 steps
    {2, -1, {0, 0, 0}},   // −26.6°, α−φ = −71.6°: in no sector
    {-1, 2, {0, 0, 0}},   // 116.6°, α−φ = 71.6°: in no sector
    {-1, 1, {0, 0, 0}},   // α−φ = 90°: beside
    {-1, -1, {0, 0, 0}},  // behind
};

// Rotating the lattice by 90° (dx, dy) -> (−dy, dx) is exact and adds 2 to
// the heading, so the hand-worked cases above carry over to every heading.
GridCell rotate90(int dx, int dy, int quarter_turns) {
  for (int i = 0; i < quarter_turns; ++i) {
    const int t = dx;
    dx = -dy;
    dy = t;
  }
  return {dx, dy};
}

class SensorAllHeadings : public ::testing::TestWithParam<int> {};

TEST_P(SensorAllHeadings, SingleObstacleInEmptyMap) {
  const int heading = GetParam();
  const int quarter_turns = heading / 2;
  const SectorSensor sensor = makeSensor();
  const GridPose pose{5, 5, heading};  // 11x11: the border is 6 steps away
  auto run = [&](const ObstacleCase& c) {
    const GridCell off = rotate90(c.dx, c.dy, quarter_turns);
    GridMap map(11, 11);
    map.setOccupied(pose.x + off.x, pose.y + off.y, true);
    SCOPED_TRACE(::testing::Message()
                 << "heading " << heading << " obstacle offset (" << off.x << "," << off.y << ")");
    EXPECT_EQ(readingOf(measure(sensor, map, pose, {0, 0})), c.expected);
  };
  if (heading % 2 == 0) {
    for (const auto& c : kAxisCases) run(c);
  } else {
    for (const auto& c : kDiagonalCases) run(c);
  }
  // Empty map: nothing within range.
  EXPECT_EQ(readingOf(measure(sensor, GridMap(11, 11), pose, {0, 0})), (Reading{0, 0, 0}));
}

TEST_P(SensorAllHeadings, EachActionTargetIsTheOnlyOneStepCellOfItsSector) {
  // Under corner_cutting allow, sector i reads 1 exactly when action i's
  // target is occupied (docs/paper-mapping.md §9).
  const int heading = GetParam();
  const SectorSensor sensor = makeSensor();
  const GridPose pose{5, 5, heading};
  for (int a = 0; a < 3; ++a) {
    const GridPose target = grid::kinematicStep(pose, a);
    GridMap map(11, 11);
    map.setOccupied(target.x, target.y, true);
    Reading expected{0, 0, 0};
    expected[static_cast<std::size_t>(a)] = 1;
    EXPECT_EQ(readingOf(measure(sensor, map, pose, {0, 0})), expected) << "action " << a;
  }
}

INSTANTIATE_TEST_SUITE_P(Headings, SensorAllHeadings, ::testing::Range(0, 8),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return "h" + std::to_string(p.param);
                         });

TEST(SectorSensor, NearestObstacleWins) {
  const SectorSensor sensor = makeSensor();
  GridMap map(11, 11);
  map.setOccupied(8, 8, true);  // (3,3): left 3
  map.setOccupied(7, 6, true);  // (2,1): left 2
  map.setOccupied(8, 5, true);  // (3,0): front 3
  map.setOccupied(6, 5, true);  // (1,0): front 1
  EXPECT_EQ(readingOf(measure(sensor, map, {5, 5, 0}, {0, 0})), (Reading{2, 1, 0}));
}

TEST(SectorSensor, MapBorderCountsAsOccupied) {
  const SectorSensor sensor = makeSensor();
  const GridMap map(11, 11);
  // (0,0) facing SW: a1 -> (0,−1), a2 -> (−1,−1), a3 -> (−1,0), all off the map.
  EXPECT_EQ(readingOf(measure(sensor, map, {0, 0, 5}, {5, 5})), (Reading{1, 1, 1}));
  // (0,0) facing E: left cells all have dx, dy >= 1 (inside); front (1,0), (2,0),
  // (3,0), (3,1) inside but (3,−1) is off the map at 3 steps; right (1,−1) off.
  EXPECT_EQ(readingOf(measure(sensor, map, {0, 0, 0}, {5, 5})), (Reading{0, 3, 1}));
  // (0,5) facing N: left = west side, (−1,6) is off at 1 step; front (0,6),
  // (0,7), (0,8), (1,8) inside, (−1,8) off at 3 steps; right all inside.
  EXPECT_EQ(readingOf(measure(sensor, map, {0, 5, 2}, {5, 5})), (Reading{1, 3, 0}));
  // (5,0) facing W: left = south side, off at 1 step; front (−3,−1) off at 3.
  EXPECT_EQ(readingOf(measure(sensor, map, {5, 0, 4}, {5, 5})), (Reading{1, 3, 0}));
  // (5,1) facing S, one row above the bottom: left (east-south) (6,0) inside,
  // (6,−1) off at 2; front (5,0) inside, (5,−1) off at 2; right (4,0) inside,
  // (4,−1) off at 2.
  EXPECT_EQ(readingOf(measure(sensor, map, {5, 1, 6}, {5, 5})), (Reading{2, 2, 2}));
  // (10,10) facing NE: all three targets are off the map.
  EXPECT_EQ(readingOf(measure(sensor, map, {10, 10, 1}, {5, 5})), (Reading{1, 1, 1}));
  // (10,5) facing SE: left (= east) off at 1; front (11,4) off at 1; right
  // (south) (10,4), (10,3), (10,2), (9,2) inside, (11,2) off at 3.
  EXPECT_EQ(readingOf(measure(sensor, map, {10, 5, 7}, {5, 5})), (Reading{1, 1, 3}));
  // (9,5) facing NW: the east border is behind, unseen.
  EXPECT_EQ(readingOf(measure(sensor, map, {9, 5, 3}, {5, 5})), (Reading{0, 0, 0}));
}

TEST(SectorSensor, YawOutsideZeroToTwoPiUsesTheSameHeading) {
  const SectorSensor sensor = makeSensor();
  GridMap map(11, 11);
  map.setOccupied(6, 4, true);  // offset (1,−1): a3's target for heading 0
  grid::GridWorld world(map);
  Eigen::VectorXd out(5);
  const Eigen::Vector2d c = map.cellCentre({5, 5});
  sensor.measure(world, {c.x(), c.y(), 2 * M_PI}, c + Eigen::Vector2d(3, 0), out);
  EXPECT_EQ(readingOf(out), (Reading{0, 0, 1}));
  // Yaw −45° is heading 7: (1,−1) is straight ahead.
  sensor.measure(world, {c.x(), c.y(), -M_PI / 4}, c + Eigen::Vector2d(3, 0), out);
  EXPECT_EQ(readingOf(out), (Reading{0, 1, 0}));
}

TEST(SectorSensor, GoalDistanceAndBearing) {
  const SectorSensor sensor = makeSensor();
  const GridMap map(11, 11);
  // Goal at offset (3,4): distance 5, direction atan2(4,3) = 0.927295218 rad.
  // Bearing = α − h·45°, wrapped into (−π, π]:
  const double expected_bearing[8] = {
      0.9272952180016122,   // h0: α
      0.1418970546041639,   // h1: α − π/4
      -0.6435011087932844,  // h2: α − π/2, goal on the right
      -1.4288992721907328,  // h3
      -2.2142974355881810,  // h4: α − π
      -2.9996955989856291,  // h5: α − 5π/4, still > −π
      2.4980915447965089,   // h6: α − 3π/2 = −3.785 wraps to +2.498
      1.7126933813990606,   // h7: α − 7π/4 = −4.571 wraps to +1.713
  };
  for (int h = 0; h < 8; ++h) {
    const Eigen::VectorXd v = measure(sensor, map, {5, 5, h}, {8, 9});
    EXPECT_NEAR(v(3), 5.0, 1e-12) << h;
    EXPECT_NEAR(v(4), expected_bearing[h], 1e-12) << h;
  }
  // Goal straight behind: +π, not −π.
  EXPECT_DOUBLE_EQ(measure(sensor, map, {5, 5, 0}, {2, 5})(4), M_PI);
  EXPECT_DOUBLE_EQ(measure(sensor, map, {5, 5, 4}, {8, 5})(4), M_PI);
  // Goal on the robot's own cell: distance 0, bearing 0.
  const Eigen::VectorXd same = measure(sensor, map, {5, 5, 3}, {5, 5});
  EXPECT_DOUBLE_EQ(same(3), 0.0);
  EXPECT_DOUBLE_EQ(same(4), 0.0);
}

TEST(SectorSensor, ScaledAndShiftedMapMeasuresInSteps) {
  // Resolution 0.5, origin (−2, 1): cell (5,5) is at world (0.75, 3.75) and
  // cell (8,9) at (2.25, 5.75), 2.5 world units apart = 5 steps of 0.5.
  const SectorSensor sensor = makeSensor();
  GridMap map(11, 11, 0.5, Eigen::Vector2d(-2.0, 1.0));
  map.setOccupied(7, 6, true);  // offset (2,1) from (5,5): left, 2 steps for heading 0
  const Eigen::VectorXd v = measure(sensor, map, {5, 5, 0}, {8, 9});
  EXPECT_EQ(readingOf(v), (Reading{2, 0, 0}));
  EXPECT_NEAR(v(3), 5.0, 1e-12);
  EXPECT_NEAR(v(4), std::atan2(4.0, 3.0), 1e-12);
}

TEST(SectorSensor, ExplicitStepOverridesResolution) {
  // step 1.0 on a 0.5-resolution map: sample k lies 2k cells away, so range 3
  // reaches 6 cells (a 21x21 map keeps the border out of reach from (10,10)).
  // An obstacle 2 cells ahead reads 1 step; a goal 2.5 world units away reads 2.5.
  Params p("test");
  p.set("step", 1.0);
  const SectorSensor sensor = makeSensor(p);
  GridMap map(21, 21, 0.5);
  map.setOccupied(12, 10, true);
  const Eigen::VectorXd v = measure(sensor, map, {10, 10, 0}, {13, 14});
  EXPECT_EQ(readingOf(v), (Reading{0, 1, 0}));
  EXPECT_NEAR(v(3), 2.5, 1e-12);
  // The cell in between (11,10) is never sampled.
  GridMap between(21, 21, 0.5);
  between.setOccupied(11, 10, true);
  EXPECT_EQ(readingOf(measure(sensor, between, {10, 10, 0}, {13, 14})), (Reading{0, 0, 0}));
}

TEST(SectorSensor, UnknownOptionIsRejectedAfterConfigure) {
  Params p("test");
  p.set("goal_offset_features", true);  // an experiment that did not stay in the paper's sensor
  SectorSensor sensor;
  sensor.configure(p);
  EXPECT_THROW(p.rejectUnusedKeys("sector3"), ConfigError);
}

// ---------------------------------------------------------------------------
// configure / spec / normalisation
// ---------------------------------------------------------------------------

void expectConfigError(Params p, const std::string& key) {
  test::expectConfigErrorNaming<SectorSensor>(std::move(p), key);
}

TEST(SectorSensor, ConfigureRejectsBadParams) {
  expectConfigError(Params("t").set("range", 0), "range");
  expectConfigError(Params("t").set("range", -3), "range");
  expectConfigError(Params("t").set("range", 17), "range");
  expectConfigError(Params("t").set("goal_distance_max", -1.0), "goal_distance_max");
  expectConfigError(Params("t").set("goal_distance_max", 0.0), "goal_distance_max");
  expectConfigError(Params("t").set("step", -0.5), "step");
  expectConfigError(Params("t").set("range", "three"), "range");
}

TEST(SectorSensor, SpecDefaults) {
  const SensorSpec spec = makeSensor().spec();
  ASSERT_EQ(spec.features.dim(), 5);
  EXPECT_EQ(spec.features.names, (std::vector<std::string>{"d_left", "d_front", "d_right",
                                                           "goal_distance", "goal_bearing"}));
  Eigen::VectorXd low(5), high(5);
  low << 0, 0, 0, 0, -M_PI;
  high << 3, 3, 3, 30, M_PI;
  EXPECT_EQ(spec.features.low, low);
  EXPECT_EQ(spec.features.high, high);
  EXPECT_EQ(spec.featuresWithRole(feature_role::kObstacleDistance), (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(spec.obstacle_range, 3.0);
  EXPECT_EQ(spec.featuresWithRole(feature_role::kBlockedAction), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(spec.featuresWithRole(feature_role::kGoalDistance), (std::vector<int>{3}));
  EXPECT_EQ(spec.featuresWithRole(feature_role::kGoalBearing), (std::vector<int>{4}));
}

TEST(SectorSensor, SpecFollowsParams) {
  Params p("t");
  p.set("range", 2).set("goal_distance_max", 12.5);
  const SectorSensor sensor = makeSensor(p);
  const SensorSpec spec = sensor.spec();
  Eigen::VectorXd high(5);
  high << 2, 2, 2, 12.5, M_PI;
  EXPECT_EQ(spec.features.high, high);
  EXPECT_DOUBLE_EQ(spec.obstacle_range, 2.0);
  // Range 2: an obstacle 3 steps ahead is no longer seen.
  GridMap map(11, 11);
  map.setOccupied(8, 5, true);
  EXPECT_EQ(readingOf(measure(sensor, map, {5, 5, 0}, {0, 0})), (Reading{0, 0, 0}));
  // Defaults are written back into the params (config as used).
  Params q("t");
  makeSensor(q);
  EXPECT_EQ(q.getInt("range"), 3);
  EXPECT_DOUBLE_EQ(q.getDouble("goal_distance_max"), 30.0);
}

TEST(Normalize, ScalesByBoundsAndClips) {
  const BoxSpace bounds = makeSensor().spec().features;
  Eigen::VectorXd raw(5), out(5);
  // d = 3, 0, 1.5 -> 1, 0, 0.5; goal distance 45 > 30 clips to 1; bearing −π -> 0.
  raw << 3, 0, 1.5, 45, -M_PI;
  normalizeInto(raw, bounds, out);
  Eigen::VectorXd expected(5);
  expected << 1, 0, 0.5, 1, 0;
  EXPECT_TRUE(out.isApprox(expected, 1e-12)) << out.transpose();
  // Bearing π/2 -> 0.75; goal distance 7.5 -> 0.25; below-range values clip to 0.
  raw << -1, 2, 7, 7.5, M_PI / 2;
  normalizeInto(raw, bounds, out);
  expected << 0, 2.0 / 3.0, 1, 0.25, 0.75;
  EXPECT_TRUE(out.isApprox(expected, 1e-12)) << out.transpose();
  EXPECT_GE(out.minCoeff(), 0.0);
  EXPECT_LE(out.maxCoeff(), 1.0);
}

}  // namespace
}  // namespace qplan::plugins
