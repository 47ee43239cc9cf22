// point_world driven directly, with the three-sector sensor measuring through
// its DiscWorld: tasks, motion, outcomes and episode metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "point_world.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "sector_sensor.hpp"

namespace qplan::plugins {
namespace {

std::unique_ptr<PointWorld> makeWorld(Params params) {
  auto sensor = std::make_unique<SectorSensor>();
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  auto env = std::make_unique<PointWorld>();
  env->configure(params, adoptInProcess<Sensor>(std::move(sensor)));
  return env;
}

TEST(DiscWorld, OccupiedInsideDiscsAndOutsideTheSquare) {
  const DiscWorld world(10.0, {{{5.0, 5.0}, 1.0}}, 0.5);
  EXPECT_TRUE(world.occupiedAt({5.0, 5.9}));
  EXPECT_TRUE(world.occupiedAt({6.0, 5.0}));  // on the rim
  EXPECT_FALSE(world.occupiedAt({6.1, 5.0}));
  EXPECT_TRUE(world.occupiedAt({-0.01, 3.0}));
  EXPECT_TRUE(world.occupiedAt({3.0, 10.01}));
  EXPECT_FALSE(world.occupiedAt({0.0, 0.0}));
  EXPECT_EQ(world.resolution(), 0.5);
  // A segment passing through the disc hits it though both ends are free.
  EXPECT_TRUE(world.segmentHits({3.0, 5.0}, {7.0, 5.0}));
  EXPECT_FALSE(world.segmentHits({3.0, 7.0}, {7.0, 7.0}));
  EXPECT_TRUE(world.segmentHits({9.5, 1.0}, {10.5, 1.0}));
}

TEST(PointTask, IsAPureFunctionOfTheSeedAndRespectsTheClearances) {
  const PointWorldConfig c;
  std::set<double> distinct;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const PointTask a = generatePointTask(c, seed);
    const PointTask b = generatePointTask(c, seed);
    EXPECT_EQ(a.goal, b.goal);
    EXPECT_EQ(a.start.x, b.start.x);
    EXPECT_EQ(a.start.yaw, b.start.yaw);
    ASSERT_EQ(a.world.discs().size(), b.world.discs().size());
    distinct.insert(a.goal.x());
    const Eigen::Vector2d start(a.start.x, a.start.y);
    EXPECT_GE((a.goal - start).norm(), c.min_start_goal_distance);
    for (const Disc& d : a.world.discs()) {
      EXPECT_GE((start - d.centre).norm(), d.radius + c.step);
      EXPECT_GE((a.goal - d.centre).norm(), d.radius + c.step);
      EXPECT_GE(d.centre.minCoeff() - d.radius, c.clearance - 1e-12);
      EXPECT_LE(d.centre.maxCoeff() + d.radius, c.size - c.clearance + 1e-12);
    }
    const Eigen::Vector2d heading(std::cos(a.start.yaw), std::sin(a.start.yaw));
    EXPECT_NEAR(heading.dot((a.goal - start).normalized()), 1.0, 1e-12) << "start faces the goal";
  }
  EXPECT_GE(distinct.size(), 190u);
}

TEST(PointWorldEnv, StraightOnInAnEmptySquareReachesTheGoalOptimally) {
  Params params("env");
  params.set("obstacles", 0);
  auto env = makeWorld(params);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const ResetResult r = env->reset(seed, ResetOptions{});
    EXPECT_EQ(r.mask.count(), 3);
    EXPECT_EQ(env->episodeMetrics(false).path_length, 0.0);
    StepResult s;
    int steps = 0;
    do {
      s = env->step(1);
      ++steps;
    } while (!s.terminated && !s.truncated);
    ASSERT_EQ(s.outcome, Outcome::Success) << seed;
    EXPECT_TRUE(s.terminated);
    EXPECT_EQ(s.reward, 10.0);
    const EpisodeMetrics m = env->episodeMetrics(true);
    EXPECT_EQ(m.path_length, steps * 1.0);
    EXPECT_EQ(m.optimal_steps, static_cast<double>(steps)) << "straight on is optimal";
    EXPECT_LE(m.optimal_length, m.path_length);
    EXPECT_GT(m.optimal_length, m.path_length - 1.0);
    EXPECT_ANY_THROW(env->step(1)) << "the episode ended";
  }
}

TEST(PointWorldEnv, TurningInCirclesTruncatesAndDrivingIntoAWallCollides) {
  Params params("env");
  params.set("obstacles", 0);
  params.set("max_steps", 8);
  auto env = makeWorld(params);
  env->reset(3, ResetOptions{});
  StepResult s;
  for (int i = 0; i < 8; ++i) {
    ASSERT_FALSE(s.terminated || s.truncated);
    s = env->step(0);  // eight 45° left turns: a closed octagon
  }
  EXPECT_EQ(s.outcome, Outcome::Truncated);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminated);
  EXPECT_NEAR(env->pose().x, env->task().start.x, 1e-9);

  Params wide("env");
  wide.set("obstacles", 0);
  wide.set("max_steps", 1000);
  env = makeWorld(wide);
  env->reset(4, ResetOptions{});
  env->step(0);
  env->step(0);
  env->step(0);
  env->step(0);  // now facing away from the goal: drive on until the wall
  do s = env->step(1);
  while (s.outcome == Outcome::Running);
  EXPECT_EQ(s.outcome, Outcome::Collision);
  EXPECT_TRUE(s.terminated);
  EXPECT_EQ(s.reward, -10.0);
  EXPECT_FALSE(env->task().world.occupiedAt({env->pose().x, env->pose().y}))
      << "a colliding move is not executed";
}

TEST(PointWorldEnv, Sector3SeesTheDiscsThroughTheWorldQuery) {
  Params params("env");
  auto env = makeWorld(params);
  bool saw_obstacle = false;
  for (std::uint64_t seed = 0; seed < 50 && !saw_obstacle; ++seed) {
    const ResetResult r = env->reset(seed, ResetOptions{});
    ASSERT_EQ(r.observation.size(), 5);
    for (int k = 0; k < 3; ++k) saw_obstacle = saw_obstacle || r.observation(k) > 0.0;
  }
  EXPECT_TRUE(saw_obstacle);
}

TEST(PointWorldEnv, RejectsInconsistentParams) {
  Params params("env");
  params.set("min_start_goal_distance", 0.5);
  EXPECT_THROW(makeWorld(params), ConfigError);
  Params radii("env");
  radii.set("radius_min", 2.0);
  radii.set("radius_max", 1.0);
  EXPECT_THROW(makeWorld(radii), ConfigError);
}

}  // namespace
}  // namespace qplan::plugins
