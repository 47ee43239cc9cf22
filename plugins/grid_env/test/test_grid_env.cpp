// GridEnv (docs/paper-mapping.md §1-3) driven directly, with the three-sector
// sensor; the 7x7 corner task and the helpers: grid_env_test_support.hpp.
#include <gtest/gtest.h>

#include "grid_env_test_support.hpp"

namespace qplan::plugins {
namespace {

// ---------------------------------------------------------------------------
// reset()
// ---------------------------------------------------------------------------

TEST(GridEnvReset, SameSeedSameTaskDifferentSeedsDiffer) {
  auto a = makeEnv(Params("env"));
  auto b = makeEnv(Params("env"));
  std::set<std::vector<int>> distinct;
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    const ResetResult ra = a->reset(seed, ResetOptions{});
    const GridEpisode ea = a->gridEpisode();
    const ResetResult rb = b->reset(seed, ResetOptions{});
    const GridEpisode& eb = b->gridEpisode();
    EXPECT_EQ(ea.start, eb.start);
    EXPECT_EQ(ea.goal, eb.goal);
    EXPECT_EQ(ra.observation, rb.observation);
    EXPECT_EQ(ra.mask, rb.mask);
    EXPECT_EQ(ea.map.toRows(), eb.map.toRows());
    // Reset again on the same object after other seeds: still the same task.
    a->reset(seed + 1000, ResetOptions{});
    const ResetResult again = a->reset(seed, ResetOptions{});
    EXPECT_EQ(a->gridEpisode().start, ea.start);
    EXPECT_EQ(a->gridEpisode().goal, ea.goal);
    EXPECT_EQ(again.observation, ra.observation);
    distinct.insert({ea.start.x, ea.start.y, ea.start.heading, ea.goal.x, ea.goal.y});
  }
  // 30 seeds on a 21x21 map: practically all tasks differ.
  EXPECT_GE(distinct.size(), 25u);
}

TEST(GridEnvReset, EpisodeStartsClean) {
  auto env = makeEnv(Params("env"));
  env->reset(3, ResetOptions{});
  env->step(1);
  env->step(1);
  const ResetResult r = env->reset(4, ResetOptions{});
  const GridEpisode& e = env->gridEpisode();
  EXPECT_TRUE(e.actions.empty());
  ASSERT_EQ(e.poses.size(), 1u);
  EXPECT_EQ(e.poses[0], e.start);
  EXPECT_EQ(e.outcome, Outcome::Running);
  EXPECT_EQ(e.map.width(), 21);
  EXPECT_EQ(e.map.height(), 21);
  EXPECT_EQ(e.map.occupiedCount(), 0);  // generator "empty"
  EXPECT_EQ(r.observation.size(), 5);
  EXPECT_EQ(env->observationSpace().dim(), 5);
  EXPECT_EQ(env->actionSpace().n, 3);
  EXPECT_EQ(gridEpisodeOf(*env), &env->gridEpisode());  // grid based: a GridEpisodeSource
  EXPECT_TRUE(env->capabilities().supports_deadlock);
}

TEST(GridEnvMetrics, EpisodeMetricsAreTheMotionModelOnes) {
  auto env = makeEnv(Params("env"));
  env->reset(5, ResetOptions{});
  const GridEpisode& e = env->gridEpisode();
  EpisodeMetrics m = env->episodeMetrics(false);
  EXPECT_EQ(m.path_length, 0.0);
  EXPECT_TRUE(std::isnan(m.optimal_length));
  EXPECT_TRUE(std::isnan(m.optimal_steps));
  for (int i = 0; i < 3; ++i)
    if (env->step(1).terminated) break;
  m = env->episodeMetrics(true);
  EXPECT_EQ(m.path_length, grid::pathLength(e.poses));
  const auto optimal = grid::motionModelOptimalLength(e.map, e.start, e.goal, CornerCutting::Allow);
  const auto fewest = grid::motionModelMinSteps(e.map, e.start, e.goal, CornerCutting::Allow);
  ASSERT_TRUE(optimal && fewest);
  EXPECT_EQ(m.optimal_length, *optimal);
  EXPECT_EQ(m.optimal_steps, static_cast<double>(*fewest));
}

// The optimum is kept per task seed (evaluation replays one task set every
// round): interleaved seeds, revisited after other tasks and after more than
// the cache holds, still give each task's own motion-model optimum.
TEST(GridEnvMetrics, OptimumPerSeedSurvivesInterleavedTasks) {
  Params p("env");
  p.set("generator", std::string("dense"));
  p.set("obstacle_density", 0.2);
  auto env = makeEnv(p);
  auto expectOwnOptimum = [&](std::uint64_t seed) {
    env->reset(seed, ResetOptions{});
    const GridEpisode& e = env->gridEpisode();
    const EpisodeMetrics m = env->episodeMetrics(true);
    const auto optimal =
        grid::motionModelOptimalLength(e.map, e.start, e.goal, CornerCutting::Allow);
    ASSERT_TRUE(optimal) << "seed " << seed;
    EXPECT_EQ(m.optimal_length, *optimal) << "seed " << seed;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (std::uint64_t seed : {11u, 12u, 11u, 13u, 12u}) expectOwnOptimum(seed);
  for (std::uint64_t seed = 100; seed < 100 + 4200; ++seed) {  // past the cache's 4096
    if (seed % 97 == 0) {
      expectOwnOptimum(seed);
    } else {
      env->reset(seed, ResetOptions{});
      env->episodeMetrics(true);
    }
  }
  expectOwnOptimum(11);
  expectOwnOptimum(4299);
}

TEST(GridEnvReset, StartHeadingPointsAtGoal) {
  auto env = makeEnv(Params("env"));
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const ResetResult r = env->reset(seed, ResetOptions{});
    const GridEpisode& e = env->gridEpisode();
    // The nearest of the 8 headings: within 22.5° of the goal direction.
    const double alpha = std::atan2(e.goal.y - e.start.y, e.goal.x - e.start.x);
    const double diff = std::remainder(alpha - e.start.heading * M_PI / 4, 2 * M_PI);
    EXPECT_LE(std::fabs(diff), M_PI / 8 + 1e-9) << "seed " << seed;
    // ... and the observed goal bearing (normalised over [−π, π]) agrees.
    const double bearing = r.observation(4) * 2 * M_PI - M_PI;
    EXPECT_NEAR(bearing, diff, 1e-9) << "seed " << seed;
  }
}

TEST(GridEnvReset, RandomStartHeadingOption) {
  Params p("env");
  p.set("start_heading", "random");
  auto env = makeEnv(p);
  std::set<int> headings;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    env->reset(seed, ResetOptions{});
    headings.insert(env->gridEpisode().start.heading);
  }
  EXPECT_EQ(headings.size(), 8u);
}

TEST(GridEnvReset, MinStartGoalDistanceHonoured) {
  Params p("env");
  p.set("width", 10).set("height", 10).set("min_start_goal_distance", 6.0);
  auto env = makeEnv(p);
  double closest = 1e9;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const ResetResult r = env->reset(seed, ResetOptions{});
    const GridEpisode& e = env->gridEpisode();
    ASSERT_TRUE(e.map.inBounds(e.start.x, e.start.y));
    ASSERT_TRUE(e.map.inBounds(e.goal.x, e.goal.y));
    const double d = goalDistance(e.start, e.goal);
    EXPECT_GE(d, 6.0) << "seed " << seed;
    closest = std::min(closest, d);
    // The observation's goal distance is the same Euclidean distance (D_max 30).
    EXPECT_NEAR(r.observation(3) * 30.0, d, 1e-9);
  }
  // Not vacuous: distances near the limit occur (6.0 itself, e.g. (0,0)-(6,0)).
  EXPECT_LT(closest, 6.1);
}

// ---------------------------------------------------------------------------
// Rewards (eq. 8) and episode ends
// ---------------------------------------------------------------------------

TEST(GridEnvReward, HandWorkedEpisodeToTheGoal) {
  Params p = cornerParams();
  p.child("reward", true).set("r_target", 7.0);
  auto env = makeEnv(p);
  const std::uint64_t seed = cornerSeed(*env);
  const ResetResult r0 = env->reset(seed, ResetOptions{});
  ASSERT_EQ(env->gridEpisode().start, (GridPose{0, 0, 1}));
  // At (0,0) facing NE: left cells (0,1) (0,2) (0,3) (1,3) inside, (−1,3) off
  // at 3 steps; front all inside; right (3,−1) off at 3 steps.
  EXPECT_EQ(readings(r0.observation), (std::array<int, 3>{3, 0, 3}));

  // reward = (D_before − D_now)/(μ·D_now) + (d_now − d_before)/η, μ = 1, η = 3.
  // Step 1, (0,0) -> (1,1): D 6√2 -> 5√2 gives 1/5; d 3 -> none (4) gives 1/3.
  // Step 2, (1,1) -> (2,2): D 5√2 -> 4√2 gives 1/4; d 4 -> 4.
  // Step 3, (2,2) -> (3,3): 1/3; d 4 -> 4.
  // Step 4, (3,3) -> (4,4): 1/2; at (4,4) left (4,7), front (7,7), right
  //   (7,4) are off the map at 3 steps: d 4 -> 3 gives −1/3.
  // Step 5, (4,4) -> (5,5): D 2√2 -> √2 gives 1; all three sectors read 2
  //   ((5,7), (7,7), (7,5) off): d 3 -> 2 gives −1/3.
  // Step 6 reaches (6,6): r_target.
  const double expected[6] = {1.0 / 5 + 1.0 / 3, 1.0 / 4,       1.0 / 3,
                              1.0 / 2 - 1.0 / 3, 1.0 - 1.0 / 3, 7.0};
  const std::array<int, 3> expected_readings[5] = {
      {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {3, 3, 3}, {2, 2, 2}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(::testing::Message() << "step " << i + 1);
    const StepResult s = env->step(grid::kForwardAction);
    EXPECT_NEAR(s.reward, expected[i], 1e-12);
    if (i < 5) {
      EXPECT_EQ(readings(s.observation), expected_readings[i]);
      EXPECT_EQ(s.outcome, Outcome::Running);
      EXPECT_FALSE(s.terminated);
      EXPECT_FALSE(s.truncated);
    } else {
      EXPECT_EQ(s.outcome, Outcome::Success);
      EXPECT_TRUE(s.terminated);
      EXPECT_FALSE(s.truncated);
    }
  }
  const GridEpisode& e = env->gridEpisode();
  EXPECT_EQ(e.outcome, Outcome::Success);
  EXPECT_EQ(e.actions, (std::vector<int>(6, 1)));
  ASSERT_EQ(e.poses.size(), 7u);
  EXPECT_EQ(e.poses.back(), (GridPose{6, 6, 1}));
  EXPECT_THROW(env->step(1), std::logic_error);  // the episode is over
}

TEST(GridEnvReward, MuAndEtaAreUsed) {
  Params p = cornerParams();
  p.child("reward", true).set("mu", 2.0).set("eta", 4.0);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  // Step 1: (√2)/(2·5√2) + (4 − 3)/4 = 0.1 + 0.25.
  EXPECT_NEAR(env->step(1).reward, 0.35, 1e-12);
}

TEST(GridEnvReward, ShapingRewardFunction) {
  RewardConfig c;  // μ = 1, η = 3
  EXPECT_NEAR(shapingReward(c, 6 * kSqrt2, 5 * kSqrt2, 3.0, 4.0), 1.0 / 5 + 1.0 / 3, 1e-12);
  // Moving away and closer to an obstacle: (5 − 6)/6 + (1 − 4)/3.
  EXPECT_NEAR(shapingReward(c, 5.0, 6.0, 4.0, 1.0), -1.0 / 6 - 1.0, 1e-12);
  c.mu = 0.5;
  c.eta = 2.0;
  EXPECT_NEAR(shapingReward(c, 4.0, 2.0, 2.0, 3.0), 2.0 / (0.5 * 2.0) + 0.5, 1e-12);
}

TEST(GridEnvReward, RandomWalksMatchEq8FromEpisodePoses) {
  // Every ordinary step's reward from D (episode poses) and d (observations).
  auto env = makeEnv(Params("env"));
  Rng rng(11);
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    ResetResult r = env->reset(seed, ResetOptions{});
    Eigen::VectorXd obs = r.observation;
    for (int t = 0; t < 200; ++t) {
      const int action = static_cast<int>(rng.uniformIndex(3));
      const GridEpisode& e = env->gridEpisode();
      const GridPose before = e.poses.back();
      const StepResult s = env->step(action);
      if (s.outcome != Outcome::Running && s.outcome != Outcome::Truncated) {
        if (s.outcome == Outcome::Collision) {
          EXPECT_DOUBLE_EQ(s.reward, -10.0);
          EXPECT_TRUE(grid::stepCollides(e.map, before, action, CornerCutting::Allow));
        }
        if (s.outcome == Outcome::Success) {
          EXPECT_DOUBLE_EQ(s.reward, 10.0);
        }
        break;
      }
      const GridPose now = e.poses.back();
      const double expected =
          (goalDistance(before, e.goal) - goalDistance(now, e.goal)) / goalDistance(now, e.goal) +
          (obstacleTerm(readings(s.observation)) - obstacleTerm(readings(obs))) / 3.0;
      EXPECT_NEAR(s.reward, expected, 1e-9);
      ++checked;
      obs = s.observation;
      if (s.truncated) break;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(GridEnvReward, CollisionIsTerminalWithRObstacle) {
  Params p = cornerParams();
  p.child("reward", true).set("r_obstacle", -7.0);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  // a3 from (0,0) NE turns E to (1,0). Readings there: front (4,−1) off at 3,
  // right (2,−1) off at 1. Reward: (6√2 − √61)/√61 + (1 − 3)/3.
  const StepResult s1 = env->step(grid::kTurnRightAction);
  EXPECT_EQ(readings(s1.observation), (std::array<int, 3>{0, 3, 1}));
  EXPECT_NEAR(s1.reward, (6 * kSqrt2 - std::sqrt(61.0)) / std::sqrt(61.0) - 2.0 / 3.0, 1e-12);
  EXPECT_EQ(s1.outcome, Outcome::Running);
  // a3 again turns SE to (2,−1): off the map.
  const StepResult s2 = env->step(grid::kTurnRightAction);
  EXPECT_EQ(s2.outcome, Outcome::Collision);
  EXPECT_DOUBLE_EQ(s2.reward, -7.0);
  EXPECT_TRUE(s2.terminated);
  EXPECT_FALSE(s2.truncated);
  EXPECT_EQ(env->gridEpisode().outcome, Outcome::Collision);
  EXPECT_THROW(env->step(0), std::logic_error);
}

TEST(GridEnvReward, StepRejectsActionsOutsideTheSpace) {
  auto env = makeEnv(Params("env"));
  env->reset(1, ResetOptions{});
  EXPECT_THROW(env->step(3), std::out_of_range);
  EXPECT_THROW(env->step(-1), std::out_of_range);
}

TEST(GridEnvReward, MaxStepsTruncatesWithoutTerminating) {
  Params p = cornerParams();
  p.set("max_steps", 2);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  const StepResult s1 = env->step(1);
  EXPECT_FALSE(s1.truncated);
  EXPECT_EQ(s1.outcome, Outcome::Running);
  const StepResult s2 = env->step(1);
  EXPECT_TRUE(s2.truncated);
  EXPECT_FALSE(s2.terminated);
  EXPECT_EQ(s2.outcome, Outcome::Truncated);
  EXPECT_NEAR(s2.reward, 0.25, 1e-12);  // still the ordinary eq. 8 reward
  EXPECT_EQ(env->gridEpisode().outcome, Outcome::Truncated);
  EXPECT_THROW(env->step(1), std::logic_error);
}

TEST(GridEnvReward, SuccessOnTheLastAllowedStepIsSuccess) {
  Params p = cornerParams();
  p.set("max_steps", 6);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(env->step(1).outcome, Outcome::Running);
  const StepResult s = env->step(1);
  EXPECT_EQ(s.outcome, Outcome::Success);
  EXPECT_TRUE(s.terminated);
  EXPECT_FALSE(s.truncated);
}

TEST(GridEnvReward, DefaultMaxStepsIsFourTimesWidthPlusHeight) {
  Params p = cornerParams();
  makeEnv(p);
  EXPECT_EQ(p.getInt("max_steps"), 4 * (7 + 7));
}

TEST(GridEnvReward, LengthCost) {
  Params p = cornerParams();
  p.child("reward", true).set("length_cost", 0.1).set("r_obstacle", -5.0);
  auto env = makeEnv(p);
  const std::uint64_t seed = cornerSeed(*env);
  env->reset(seed, ResetOptions{});
  // Diagonal step: eq. 8 value minus 0.1·√2.
  EXPECT_NEAR(env->step(1).reward, 1.0 / 5 + 1.0 / 3 - 0.1 * kSqrt2, 1e-12);
  for (int i = 0; i < 4; ++i) env->step(1);
  // The successful step pays the length cost too.
  EXPECT_NEAR(env->step(1).reward, 10.0 - 0.1 * kSqrt2, 1e-12);
  // Axis step: cost 0.1; a collision pays no length cost.
  env->reset(seed, ResetOptions{});
  EXPECT_NEAR(env->step(2).reward,
              (6 * kSqrt2 - std::sqrt(61.0)) / std::sqrt(61.0) - 2.0 / 3.0 - 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(env->step(2).reward, -5.0);
}

TEST(GridEnvReward, PotentialShaping) {
  Params p = cornerParams();
  p.child("reward", true).set("shaping", "potential");
  auto env = makeEnv(p);
  const std::uint64_t seed = cornerSeed(*env);
  env->reset(seed, ResetOptions{});
  // Φ(s) = −D(s), γ = 0.95: F = γΦ(s') − Φ(s) = D_before − 0.95·D_now.
  // Step 1: 6√2 − 0.95·5√2 = 1.25√2 (the d term plays no part).
  EXPECT_NEAR(env->step(1).reward, 1.25 * kSqrt2, 1e-12);
  // Step 2: 5√2 − 0.95·4√2 = 1.2√2.
  EXPECT_NEAR(env->step(1).reward, 1.2 * kSqrt2, 1e-12);
  for (int i = 0; i < 3; ++i) env->step(1);
  // Terminal s' has Φ = 0: r_target + D_before = 10 + √2.
  EXPECT_NEAR(env->step(1).reward, 10.0 + kSqrt2, 1e-12);
  // Collision from (1,0) (D = √61): r_obstacle + √61.
  env->reset(seed, ResetOptions{});
  env->step(2);
  const StepResult c = env->step(2);
  EXPECT_EQ(c.outcome, Outcome::Collision);
  EXPECT_NEAR(c.reward, -10.0 + std::sqrt(61.0), 1e-12);
  // Written-back defaults.
  EXPECT_DOUBLE_EQ(p.child("reward").getDouble("potential_scale"), 1.0);
  EXPECT_DOUBLE_EQ(p.child("reward").getDouble("potential_gamma"), 0.95);
}

TEST(GridEnvReward, PotentialScaleAndGamma) {
  Params p = cornerParams();
  p.child("reward", true)
      .set("shaping", "potential")
      .set("potential_scale", 2.0)
      .set("potential_gamma", 0.5);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  // 2·(6√2 − 0.5·5√2) = 7√2.
  EXPECT_NEAR(env->step(1).reward, 7 * kSqrt2, 1e-12);
  EXPECT_NEAR(potentialShaping(RewardConfig{}, 3.0, 2.0), 3.0 - 0.95 * 2.0, 1e-12);
  EXPECT_NEAR(potentialShaping(RewardConfig{}, 3.0, -1.0), 3.0, 1e-12);
}

// ---------------------------------------------------------------------------
// Deadlocks
// ---------------------------------------------------------------------------

// From (0,0) NE: a2 to (3,3), then eight a1 steps circle through (3,4) (2,5)
// (1,5) (0,4) (0,3) (1,2) (2,2) back to (3,3) facing NE: the pose repeats.
const std::vector<int> kLoop = {1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0};

TEST(GridEnvDeadlock, RepeatedPoseIsDeadlockWhenDetecting) {
  auto env = makeEnv(cornerParams());
  const std::uint64_t seed = cornerSeed(*env);
  env->reset(seed, ResetOptions{true});
  for (std::size_t i = 0; i + 1 < kLoop.size(); ++i) {
    const StepResult s = env->step(kLoop[i]);
    ASSERT_EQ(s.outcome, Outcome::Running) << "step " << i;
  }
  const StepResult s = env->step(kLoop.back());
  EXPECT_EQ(env->gridEpisode().poses.back(), (GridPose{3, 3, 1}));
  EXPECT_EQ(s.outcome, Outcome::Deadlock);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminated);
  EXPECT_EQ(env->gridEpisode().outcome, Outcome::Deadlock);

  // Without detection the same walk just goes on.
  env->reset(seed, ResetOptions{false});
  StepResult last;
  for (int a : kLoop) last = env->step(a);
  EXPECT_EQ(last.outcome, Outcome::Running);
  EXPECT_FALSE(last.truncated);
}

TEST(GridEnvDeadlock, StartPoseCountsAsVisitedAndResetForgets) {
  // Eight a1 steps turn a full circle and come back to the start pose itself.
  // Pick a 21x21 task whose circle stays on the map and avoids the goal.
  auto env = makeEnv(Params("env"));
  const std::uint64_t seed = findSeed(*env, [](const GridEpisode& e) {
    GridPose p = e.start;
    for (int i = 0; i < 8; ++i) {
      p = grid::kinematicStep(p, grid::kTurnLeftAction);
      if (!e.map.inBounds(p.x, p.y) || p.cell() == e.goal) return false;
    }
    return p == e.start;
  });
  for (int round = 0; round < 2; ++round) {  // the second episode must not remember the first
    env->reset(seed, ResetOptions{true});
    for (int i = 0; i < 7; ++i)
      ASSERT_EQ(env->step(grid::kTurnLeftAction).outcome, Outcome::Running) << i;
    const StepResult s = env->step(grid::kTurnLeftAction);
    EXPECT_EQ(env->gridEpisode().poses.back(), env->gridEpisode().start);
    EXPECT_EQ(s.outcome, Outcome::Deadlock);
    EXPECT_TRUE(s.truncated);
    EXPECT_FALSE(s.terminated);
  }
}

// ---------------------------------------------------------------------------
// Memory feature: the egocentric visited-cell patch
// ---------------------------------------------------------------------------

Params memoryParams() {
  Params p = cornerParams();
  p.set("memory_patch_radius", 2);
  return p;
}

TEST(GridEnvMemory, AppendsAVisitedPatchInTheRobotFrame) {
  auto plain = makeEnv(cornerParams());
  auto env = makeEnv(memoryParams());
  const int sensor_dim = plain->observationSpace().dim();
  ASSERT_EQ(env->observationSpace().dim(), sensor_dim + 24);
  EXPECT_EQ(env->observationSpace().names.back(), "visited_patch_23");
  const std::uint64_t seed = cornerSeed(*env);
  const ResetResult r = env->reset(seed, ResetOptions{});
  EXPECT_EQ(r.observation.tail(24).sum(), 0.0);  // only the centre is visited
  EXPECT_EQ(r.observation.head(sensor_dim), plain->reset(seed, ResetOptions{}).observation);
  // (0,0) NE -> a2 -> (1,1) NE: the start cell is one diagonal step behind,
  // i.e. offset (-1,-1); NE is h1, quarter turns 0, so (u,v) = (-1,-1): flat
  // index (v+2)*5 + (u+2) = 6.
  StepResult s = env->step(1);
  Eigen::VectorXd memory = s.observation.tail(24);
  EXPECT_EQ(memory.sum(), 1.0);
  EXPECT_EQ(memory(6), 1.0);
  // a1 turns to N (h2, one quarter turn) into (1,2): visited (0,0) at (-1,-2)
  // and (1,1) at (0,-1); rotated by -90°: (u,v) = (dy,-dx) = (-2,1) and (-1,0).
  s = env->step(0);
  memory = s.observation.tail(24);
  EXPECT_EQ(memory.sum(), 2.0);
  EXPECT_EQ(memory((1 + 2) * 5 + (-2 + 2) - 1), 1.0);  // (-2, 1): after the centre, 15 - 1
  EXPECT_EQ(memory((0 + 2) * 5 + (-1 + 2)), 1.0);      // (-1, 0): before the centre, 11
}

TEST(GridEnvMemory, APoseRepeatsAsADeadlockOnlyWithoutNewCells) {
  auto env = makeEnv(memoryParams());
  const std::uint64_t seed = cornerSeed(*env);
  env->reset(seed, ResetOptions{true});
  // The first circle visits new cells, so coming back to (3,3) NE is not a
  // loop of the memory policy's state. Going round again visits none: the
  // first pose that repeats with no new cell since, (1,2) heading SE (first
  // reached when (1,2) itself was the newest cell), is the deadlock.
  std::vector<int> twice = kLoop;
  twice.insert(twice.end(), kLoop.begin() + 3, kLoop.end());
  std::size_t i = 0;
  StepResult s;
  for (; i < twice.size(); ++i) {
    s = env->step(twice[i]);
    if (s.outcome != Outcome::Running) break;
  }
  ASSERT_LT(i, twice.size());
  EXPECT_EQ(s.outcome, Outcome::Deadlock);
  EXPECT_TRUE(s.truncated);
  const auto& poses = env->gridEpisode().poses;
  EXPECT_EQ(i, 16u);  // well past the first return to (3,3) NE at step 10
  EXPECT_EQ(poses.back(), poses[9]);
  EXPECT_EQ(poses[11], (GridPose{3, 3, 1}));
}

TEST(GridEnvMemory, RejectsABadRadius) {
  Params p = cornerParams();
  p.set("memory_patch_radius", 9);
  EXPECT_THROW(makeEnv(p), ConfigError);
}

// (0,0) NE -> a2 x4 to (4,4) -> a1 x4 to (3,6) (2,6) (1,5) facing SW -> a1 to
// (1,4) facing S -> a2 x3 to (1,1) -> a3 turns SW into (0,0): facing SW in the
// corner, where every action leaves the map and all sectors read 1.
const std::vector<int> kIntoCorner = {1, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 2};

class GridEnvNoLegalAction : public ::testing::TestWithParam<const char*> {};

TEST_P(GridEnvNoLegalAction, IsReportedAsTerminalDeadlock) {
  Params p = cornerParams();
  p.set("mask", GetParam());
  p.child("reward", true).set("r_dead_end", -3.0);
  auto env = makeEnv(p);
  env->reset(cornerSeed(*env), ResetOptions{});
  for (std::size_t i = 0; i + 1 < kIntoCorner.size(); ++i) {
    const StepResult s = env->step(kIntoCorner[i]);
    ASSERT_EQ(s.outcome, Outcome::Running) << "step " << i;
    ASSERT_FALSE(s.mask.none());
  }
  const StepResult s = env->step(kIntoCorner.back());
  EXPECT_EQ(env->gridEpisode().poses.back(), (GridPose{0, 0, 5}));
  EXPECT_EQ(readings(s.observation), (std::array<int, 3>{1, 1, 1}));
  EXPECT_TRUE(s.mask.none());
  EXPECT_EQ(s.outcome, Outcome::Deadlock);
  EXPECT_TRUE(s.terminated);
  EXPECT_FALSE(s.truncated);
  EXPECT_DOUBLE_EQ(s.reward, -3.0);
}

INSTANTIATE_TEST_SUITE_P(Masks, GridEnvNoLegalAction,
                         ::testing::Values("sensor_rule", "motion_valid"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

TEST(GridEnvDeadlock, Table1AllowsEverythingOnTheUnlistedReading111) {
  // (1,1,1) is not in Table 1, so table1 alone leaves all actions "legal"
  // there; intersected with motion_valid nothing is left.
  Params p = cornerParams();
  p.set("mask", "table1");
  auto env = makeEnv(p);
  const std::uint64_t seed = cornerSeed(*env);
  env->reset(seed, ResetOptions{});
  StepResult s;
  for (int a : kIntoCorner) s = env->step(a);
  EXPECT_EQ(s.outcome, Outcome::Running);
  EXPECT_EQ(s.mask, ActionMask::all(3));

  Params q = cornerParams();
  q.set("mask", std::vector<std::string>{"table1", "motion_valid"});
  auto both = makeEnv(q);
  both->reset(seed, ResetOptions{});
  for (int a : kIntoCorner) s = both->step(a);
  EXPECT_EQ(s.outcome, Outcome::Deadlock);
  EXPECT_TRUE(s.terminated);
}

// ---------------------------------------------------------------------------
// Bad parameters
// ---------------------------------------------------------------------------

void expectEnvConfigError(Params p, const std::string& key, const std::string& also = "") {
  SCOPED_TRACE(key);
  auto sensor = std::make_unique<SectorSensor>();
  Params sp("sensor");
  sensor->configure(sp);
  GridEnv env;
  try {
    env.configure(p, adoptInProcess<Sensor>(std::move(sensor)));
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(key), std::string::npos) << what;
    if (!also.empty()) {
      EXPECT_NE(what.find(also), std::string::npos) << what;
    }
  }
}

TEST(GridEnvConfig, BadParamsNameTheKey) {
  expectEnvConfigError(Params("env.yaml").set("width", 1), "width");
  expectEnvConfigError(Params("env.yaml").set("height", 0), "height");
  expectEnvConfigError(Params("env.yaml").set("corner_cutting", "sometimes"), "corner_cutting",
                       "allow, forbid");
  expectEnvConfigError(Params("env.yaml").set("mask", std::vector<std::string>{"bogus"}), "mask",
                       "bogus");
  expectEnvConfigError(Params("env.yaml").set("mask", std::vector<std::string>{"none", "table1"}),
                       "mask");
  // 5x5: the diagonal is hypot(4,4) = 5.66.
  expectEnvConfigError(
      Params("env.yaml").set("width", 5).set("height", 5).set("min_start_goal_distance", 6.0),
      "min_start_goal_distance", "5.65");
  expectEnvConfigError(Params("env.yaml").set("min_start_goal_distance", 0.5),
                       "min_start_goal_distance");
  expectEnvConfigError(Params("env.yaml").set("max_steps", 0), "max_steps");
  expectEnvConfigError(Params("env.yaml").set("generator", "castle"),
                       "generator");  // maze is a kind of its own
  expectEnvConfigError(Params("env.yaml").set("start_heading", "north"), "start_heading");
  Params reward("env.yaml");
  reward.child("reward", true).set("mu", 0.0);
  expectEnvConfigError(reward, "reward.mu");
  Params shaping("env.yaml");
  shaping.child("reward", true).set("shaping", "quadratic");
  expectEnvConfigError(shaping, "reward.shaping");
  Params gamma("env.yaml");
  gamma.child("reward", true).set("shaping", "potential").set("potential_gamma", 1.5);
  expectEnvConfigError(gamma, "reward.potential_gamma");
  expectEnvConfigError(
      Params("env.yaml").set("mask", "table1").set("rules_file", "/nonexistent/t.csv"),
      "rules_file", "/nonexistent/t.csv");
  expectEnvConfigError(Params("env.yaml").set("mask", "table1").set("rules_file", ""),
                       "rules_file");
}

TEST(GridEnvConfig, NeedsASensor) {
  GridEnv env;
  Params p("env.yaml");
  EXPECT_THROW(env.configure(p, PluginPtr<Sensor>()), ConfigError);
}

}  // namespace
}  // namespace qplan::plugins
