// The motion models through Crowd: ORCA agents never touch (checked on the
// continuous motion between steps with closestApproach) and arrive, social
// force pushes apart by its formula, and every model is deterministic and
// keeps to the preferred speed. docs/crowd.md, "Motion models".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "alloc_counter.hpp"
#include "qplan/crowd/crowd.hpp"
#include "qplan/rng.hpp"

namespace qplan::crowd {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.25;  // CrowdNav's time step

Agent agent(Vec2 position, Vec2 goal, MotionModel model = MotionModel::Orca) {
  Agent a;
  a.position = position;
  a.goal = goal;
  a.model = model;
  return a;
}

struct RunStats {
  int steps = 0;  // steps taken (until all controlled agents arrived)
  bool arrived = false;
  double clearance = std::numeric_limits<double>::infinity();            // min gap between discs
  double wall_clearance = std::numeric_limits<double>::infinity();       // min gap disc to wall
  double worst_speed_excess = -std::numeric_limits<double>::infinity();  // max |v| - preferred
};

/// Steps `crowd` until every controlled agent is within `tolerance` of its
/// goal (or max_steps), measuring every pair's and every wall's clearance over
/// the straight motion of each step.
RunStats run(Crowd& crowd, int max_steps, double tolerance = 1e-2) {
  RunStats stats;
  std::vector<Vec2> before;
  for (int s = 0; s < max_steps; ++s) {
    before.clear();
    for (const Agent& a : crowd.agents()) before.push_back(a.position);
    crowd.step(kDt);
    const std::vector<Agent>& agents = crowd.agents();
    bool all_arrived = true;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      for (std::size_t j = i + 1; j < agents.size(); ++j) {
        const double gap =
            closestApproach(before[i], agents[i].position, before[j], agents[j].position) -
            agents[i].radius - agents[j].radius;
        stats.clearance = std::min(stats.clearance, gap);
      }
      for (const Box& wall : crowd.walls()) {
        stats.wall_clearance =
            std::min(stats.wall_clearance,
                     segmentBoxDistance(before[i], agents[i].position, wall) - agents[i].radius);
      }
      if (!agents[i].controlled) continue;
      stats.worst_speed_excess =
          std::max(stats.worst_speed_excess, agents[i].velocity.norm() - agents[i].preferred_speed);
      all_arrived = all_arrived && (agents[i].position - agents[i].goal).norm() <= tolerance;
    }
    stats.steps = s + 1;
    if (all_arrived) {
      stats.arrived = true;
      break;
    }
  }
  return stats;
}

/// n agents evenly on a circle of `radius`, each walking to the antipode.
Crowd circleSwap(int n, double radius, MotionModel model = MotionModel::Orca) {
  Crowd crowd;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * k / n;
    const Vec2 p(radius * std::cos(angle), radius * std::sin(angle));
    crowd.agents().push_back(agent(p, -p, model));
  }
  return crowd;
}

/// CrowdNav's circle crossing with n agents evenly spaced: each start moved by
/// up to +-0.5 m in x and y (CrowdNav's px_noise, py_noise at v_pref 1), the
/// goal the antipode of the start, everyone at rest.
Crowd noisyCircleSwap(int n, double radius, std::uint64_t seed, const OrcaParams& params = {}) {
  Rng rng(seed);
  Crowd crowd(params, SocialForceParams{});
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * k / n;
    const Vec2 p(radius * std::cos(angle) + rng.uniform01() - 0.5,
                 radius * std::sin(angle) + rng.uniform01() - 0.5);
    crowd.agents().push_back(agent(p, -p));
  }
  return crowd;
}

TEST(CrowdOrca, HeadOnAgentsPassWithoutTouching) {
  // 8 m apart, walking at each other on lines `offset` apart: 32 steps at
  // full speed; ORCA's detour costs a few.
  for (double offset : {1e-6, 0.01, 0.3}) {
    Crowd crowd;
    crowd.agents() = {agent({-4, offset}, {4, offset}), agent({4, -offset}, {-4, -offset})};
    const RunStats stats = run(crowd, 40);
    EXPECT_TRUE(stats.arrived) << "offset " << offset << ", after " << stats.steps << " steps";
    EXPECT_GT(stats.clearance, 0.0) << "offset " << offset;
  }
}

TEST(CrowdOrca, ExactlyHeadOnAgentsNeverTouch) {
  // Perfect symmetry gives both the same line with no sideways part: they
  // slow down facing each other (ORCA's symmetric deadlock, docs/crowd.md,
  // "Motion models"), but never touch.
  Crowd crowd;
  crowd.agents() = {agent({-4, 0}, {4, 0}), agent({4, 0}, {-4, 0})};
  const RunStats stats = run(crowd, 200);
  EXPECT_GT(stats.clearance, 0.0);
}

TEST(CrowdOrca, FourAgentsSwapAcrossACircle) {
  // CrowdNav's parameters. From rest, all four are on collision courses
  // within the 5 s horizon, so they first slow down together; the noise
  // breaks the symmetry. Straight walks would take 32 steps.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Crowd crowd = noisyCircleSwap(4, 4.0, seed);
    const RunStats stats = run(crowd, 100);  // seeds 1-20 take at most 60
    EXPECT_TRUE(stats.arrived) << "seed " << seed << ", after " << stats.steps << " steps";
    EXPECT_GT(stats.clearance, 0.0) << "seed " << seed;
  }
}

TEST(CrowdOrca, SixteenAgentsSwapAcrossACircle) {
  // CrowdNav++'s ORCA margin (radius + 0.01 + safety_space 0.15): all 16
  // meet in the middle; the margin keeps the true discs apart where the
  // crowding leaves ORCA's program infeasible (docs/crowd.md, "Motion models").
  OrcaParams params;
  params.radius_margin = 0.16;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Crowd crowd = noisyCircleSwap(16, 6.0, seed, params);
    const RunStats stats = run(crowd, 200);  // 48 straight; seeds 1-10 take at most 138
    EXPECT_TRUE(stats.arrived) << "seed " << seed << ", after " << stats.steps << " steps";
    EXPECT_GT(stats.clearance, 0.0) << "seed " << seed;
  }
}

TEST(CrowdOrca, AgentsGoAroundABoxWallWithoutEnteringIt) {
  // The box x in [3, 4], y in [-2, 3] stands across both straight lines.
  Crowd crowd;
  crowd.setWalls({Box{{3, -2}, {4, 3}}});
  crowd.agents() = {agent({0, 0}, {8, -3}), agent({8, 1}, {0, 4})};
  const RunStats stats = run(crowd, 200);
  EXPECT_TRUE(stats.arrived) << "after " << stats.steps << " steps";
  EXPECT_GT(stats.wall_clearance, 0.0);
  EXPECT_GT(stats.clearance, 0.0);
}

TEST(CrowdOrca, AnInvisibleAgentIsNotAvoided) {
  // A stands still in B's path. Visible, B goes around it; invisible, B walks
  // straight through it, exactly as the linear model would.
  for (bool visible : {true, false}) {
    Crowd crowd;
    Agent obstacle = agent({0, 0}, {0, 0});
    obstacle.visible = visible;
    obstacle.controlled = false;
    crowd.agents() = {obstacle, agent({-4, 0.05}, {4, 0.05})};
    Crowd linear;
    linear.agents() = {obstacle, agent({-4, 0.05}, {4, 0.05}, MotionModel::Linear)};
    const RunStats stats = run(crowd, 100);
    run(linear, stats.steps);
    EXPECT_TRUE(stats.arrived);
    if (visible) {
      EXPECT_GT(stats.clearance, 0.0);
    } else {
      EXPECT_LT(stats.clearance, -0.5);  // went through it
      EXPECT_EQ(crowd.agents()[1].position, linear.agents()[1].position);
    }
  }
}

TEST(CrowdCrowd, StepLeavesUncontrolledAgentsAlone) {
  Crowd crowd = circleSwap(6, 2.0);
  Agent robot = agent({0.1, 0.2}, {3, 3});
  robot.controlled = false;
  robot.velocity = {0.3, -0.4};
  crowd.agents().push_back(robot);
  for (int s = 0; s < 20; ++s) crowd.step(kDt);
  EXPECT_EQ(crowd.agents().back().position, robot.position);
  EXPECT_EQ(crowd.agents().back().velocity, robot.velocity);
  EXPECT_NE(crowd.agents().front().position, circleSwap(6, 2.0).agents().front().position);
}

TEST(CrowdCrowd, VelocityForIsWhatStepChooses) {
  Crowd crowd = circleSwap(8, 3.0);
  crowd.agents()[2].model = MotionModel::SocialForce;
  crowd.agents()[5].model = MotionModel::Linear;
  for (int s = 0; s < 12; ++s) crowd.step(kDt);
  std::vector<Vec2> predicted;
  for (int i = 0; i < 8; ++i)
    predicted.push_back(
        crowd.velocityFor(i, crowd.agents()[static_cast<std::size_t>(i)].model, kDt));
  crowd.step(kDt);
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(crowd.agents()[static_cast<std::size_t>(i)].velocity,
              predicted[static_cast<std::size_t>(i)])
        << i;
}

TEST(CrowdCrowd, BadStepAndIndex) {
  Crowd crowd = circleSwap(2, 2.0);
  EXPECT_THROW(crowd.step(0.0), std::invalid_argument);
  EXPECT_THROW(crowd.step(-0.25), std::invalid_argument);
  EXPECT_THROW(crowd.step(std::nan("")), std::invalid_argument);
  EXPECT_THROW(crowd.velocityFor(2, MotionModel::Orca, kDt), std::out_of_range);
  EXPECT_THROW(crowd.velocityFor(-1, MotionModel::Orca, kDt), std::out_of_range);
}

TEST(CrowdCrowd, ModelNamesRoundTrip) {
  for (MotionModel model : {MotionModel::Linear, MotionModel::Orca, MotionModel::SocialForce}) {
    MotionModel parsed = MotionModel::Linear;
    EXPECT_TRUE(parseMotionModel(toString(model), parsed));
    EXPECT_EQ(parsed, model);
  }
  MotionModel untouched = MotionModel::SocialForce;
  EXPECT_FALSE(parseMotionModel("ORCA", untouched));
  EXPECT_FALSE(parseMotionModel("", untouched));
  EXPECT_EQ(untouched, MotionModel::SocialForce);
}

TEST(CrowdPreferredVelocity, FullSpeedThenStopsOnTheGoal) {
  Agent a = agent({0, 0}, {3, 4});
  a.preferred_speed = 2.0;
  const Vec2 full = preferredVelocity(a, kDt);  // (3,4)/5 * 2
  EXPECT_DOUBLE_EQ(full.x(), 1.2);
  EXPECT_DOUBLE_EQ(full.y(), 1.6);
  a.position = {3, 3.75};  // 0.25 m away: slower than 2 m/s reaches it in one step
  EXPECT_EQ(preferredVelocity(a, kDt), Vec2(0, 1));
  a.position = a.goal;
  EXPECT_EQ(preferredVelocity(a, kDt), Vec2(0, 0));
}

TEST(CrowdLinear, FollowsThePreferredVelocityThroughEveryone) {
  Crowd crowd = circleSwap(5, 2.0, MotionModel::Linear);
  const RunStats stats = run(crowd, 40);
  EXPECT_TRUE(stats.arrived);
  EXPECT_EQ(stats.steps, 16);  // 4 m at 1 m/s in 0.25 s steps, through the centre together
  EXPECT_LT(stats.clearance, 0.0);
}

TEST(CrowdSocialForce, PushesTwoCloseAgentsApart) {
  // Both stand on their goals 0.5 m apart (radius 0.3): the only term is the
  // repulsion A exp((0.6 - 0.5) / B) along the line between them, times dt.
  Crowd crowd;
  crowd.agents() = {agent({0, 0}, {0, 0}, MotionModel::SocialForce),
                    agent({0.5, 0}, {0.5, 0}, MotionModel::SocialForce)};
  crowd.step(kDt);
  const double push = 2.0 * std::exp(0.1) * kDt;  // 0.5526 m/s, under the 1 m/s limit
  EXPECT_DOUBLE_EQ(crowd.agents()[0].velocity.x(), -push);
  EXPECT_DOUBLE_EQ(crowd.agents()[1].velocity.x(), push);
  EXPECT_EQ(crowd.agents()[0].velocity.y(), 0.0);
  EXPECT_GT((crowd.agents()[1].position - crowd.agents()[0].position).norm(), 0.5);
}

TEST(CrowdSocialForce, RepelsFromAWall) {
  // On its goal, 0.4 m right of the box: pushed right by A exp((0.3 - 0.4) / B) dt.
  Crowd crowd;
  crowd.setWalls({Box{{-2, -1}, {0, 1}}});
  crowd.agents() = {agent({0.4, 0.5}, {0.4, 0.5}, MotionModel::SocialForce)};
  crowd.step(kDt);
  EXPECT_DOUBLE_EQ(crowd.agents()[0].velocity.x(), 2.0 * std::exp(-0.1) * kDt);
  EXPECT_EQ(crowd.agents()[0].velocity.y(), 0.0);
  // A wall beyond neighbor_distance (10 m) is not felt.
  Crowd far;
  far.setWalls({Box{{-20, -1}, {-10, 1}}});
  far.agents() = {agent({0.4, 0.5}, {0.4, 0.5}, MotionModel::SocialForce)};
  far.step(kDt);
  EXPECT_EQ(far.agents()[0].velocity, Vec2(0, 0));
}

/// A mixed crowd with walls and randomised starts, goals and speeds.
Crowd mixedCrowd(std::uint64_t seed, int n) {
  Rng rng(seed);
  Crowd crowd;
  crowd.setWalls({Box{{-1, -1}, {1, 1}}, Box{{4, -6}, {5, -2}}});
  const MotionModel models[3] = {MotionModel::Orca, MotionModel::SocialForce, MotionModel::Linear};
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * (k + 0.3 * rng.uniform01()) / n;
    const Vec2 p(6.0 * std::cos(angle), 6.0 * std::sin(angle));
    Agent a = agent(p, -p + Vec2(rng.uniform01() - 0.5, rng.uniform01() - 0.5),
                    k % 5 == 4 ? models[static_cast<std::size_t>(k % 3)] : MotionModel::Orca);
    a.radius = 0.2 + 0.2 * rng.uniform01();
    a.preferred_speed = 0.5 + rng.uniform01();
    a.velocity = {rng.uniform01() - 0.5, rng.uniform01() - 0.5};
    crowd.agents().push_back(a);
  }
  return crowd;
}

TEST(CrowdDeterminism, SameStateGivesBitIdenticalTrajectories) {
  Crowd first = mixedCrowd(3, 24), second = mixedCrowd(3, 24);
  for (int s = 0; s < 120; ++s) {
    first.step(kDt);
    second.step(kDt);
    for (std::size_t i = 0; i < first.agents().size(); ++i) {
      ASSERT_EQ(first.agents()[i].position.x(), second.agents()[i].position.x()) << s << " " << i;
      ASSERT_EQ(first.agents()[i].position.y(), second.agents()[i].position.y()) << s << " " << i;
      ASSERT_EQ(first.agents()[i].velocity.x(), second.agents()[i].velocity.x()) << s << " " << i;
      ASSERT_EQ(first.agents()[i].velocity.y(), second.agents()[i].velocity.y()) << s << " " << i;
    }
  }
  // And the crowd did move.
  EXPECT_NE(first.agents()[0].position, mixedCrowd(3, 24).agents()[0].position);
}

class CrowdSpeed : public ::testing::TestWithParam<MotionModel> {};

/// Dense and fast: mixedCrowd's agents, all under `model`, start close, with
/// velocities above their speeds.
Crowd denseFastCrowd(MotionModel model) {
  Crowd crowd = mixedCrowd(5, 30);
  for (Agent& a : crowd.agents()) {
    a.model = model;
    a.position *= 0.4;
    a.velocity *= 6.0;
  }
  return crowd;
}

TEST_P(CrowdSpeed, NoAgentExceedsItsPreferredSpeed) {
  Crowd crowd = denseFastCrowd(GetParam());
  const RunStats stats = run(crowd, 80);
  EXPECT_LE(stats.worst_speed_excess, 0.0) << toString(GetParam());
}

TEST_P(CrowdSpeed, AMaxSpeedAboveThePreferredOneIsTheLimitInstead) {
  // CrowdNav's ORCA humans: they walk at the preferred speed and avoid at up
  // to max_speed (speedLimit).
  Crowd crowd = denseFastCrowd(GetParam());
  for (Agent& a : crowd.agents()) a.max_speed = a.preferred_speed + 0.5;
  double worst_excess = -1.0, fastest_over_preferred = -1.0;
  for (int s = 0; s < 80; ++s) {
    crowd.step(kDt);
    for (const Agent& a : crowd.agents()) {
      worst_excess = std::max(worst_excess, a.velocity.norm() - speedLimit(a));
      fastest_over_preferred =
          std::max(fastest_over_preferred, a.velocity.norm() - a.preferred_speed);
    }
  }
  EXPECT_LE(worst_excess, 0.0) << toString(GetParam());
  // Avoiding models use the room above the preferred speed; the linear
  // model walks its preferred velocity.
  if (GetParam() == MotionModel::Linear)
    EXPECT_LE(fastest_over_preferred, 0.0);
  else
    EXPECT_GT(fastest_over_preferred, 0.1) << toString(GetParam());
  Agent a;
  a.preferred_speed = 1.0;
  a.max_speed = 0.5;  // at or below the preferred speed: the preferred speed rules
  EXPECT_EQ(speedLimit(a), 1.0);
}

INSTANTIATE_TEST_SUITE_P(EachModel, CrowdSpeed,
                         ::testing::Values(MotionModel::Linear, MotionModel::Orca,
                                           MotionModel::SocialForce),
                         [](const ::testing::TestParamInfo<MotionModel>& param_info) {
                           return std::string(toString(param_info.param));
                         });

TEST(CrowdStep, DoesNotAllocateInSteadyState) {
  if (!test::kCanCountAllocations) GTEST_SKIP() << "sanitizers own malloc";
  Crowd crowd = mixedCrowd(9, 40);
  for (int s = 0; s < 5; ++s) crowd.step(kDt);  // scratch grows to size
  std::size_t allocations = 0;
  {
    test::AllocationScope scope;
    for (int s = 0; s < 20; ++s) crowd.step(kDt);
    crowd.velocityFor(3, MotionModel::SocialForce, kDt);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace qplan::crowd
