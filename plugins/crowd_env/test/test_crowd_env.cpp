// crowd_env driven directly, with agent_states and the classical baselines
// linked in: tasks, motion, outcomes, metrics and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "agent_states.hpp"
#include "crowd_env.hpp"
#include "dwa_robot.hpp"
#include "orca_robot.hpp"
#include "qplan/config.hpp"
#include "qplan/crowd/wall_index.hpp"
#include "qplan/errors.hpp"
#include "straight_line.hpp"

namespace qplan::plugins {
namespace {

std::unique_ptr<CrowdEnv> makeEnv(Params params) {
  auto sensor = std::make_unique<AgentStatesSensor>();
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  auto env = std::make_unique<CrowdEnv>();
  env->configure(params, adoptInProcess<Sensor>(std::move(sensor)));
  return env;
}

Params world(const std::string& yaml) {
  return parseConfig(yaml, "test");
}

template <class PolicyT>
std::unique_ptr<PolicyT> makePolicy(const Environment& env) {
  auto p = std::make_unique<PolicyT>();
  Params params("policy");
  PolicyContext context{env.observationSpace(), env.actionSpace(), 1, &env};
  p->configure(params, context);
  return p;
}

struct EpisodeRun {
  Outcome outcome = Outcome::Running;
  int steps = 0;
};

EpisodeRun runEpisode(CrowdEnv& env, Policy& policy, std::uint64_t seed) {
  Rng rng(0);
  ResetResult start = env.reset(seed, {});
  Eigen::VectorXd obs = start.observation;
  ActionMask mask = start.mask;
  EpisodeRun run;
  for (;;) {
    StepResult s = env.step(policy.act(obs, mask, ActMode::Greedy, rng));
    ++run.steps;
    if (s.terminated || s.truncated) {
      run.outcome = s.outcome;
      return run;
    }
    obs = s.observation;
    mask = s.mask;
  }
}

double named(const EpisodeMetrics& m, const std::string& name) {
  for (const auto& [key, value] : m.named)
    if (key == name) return value;
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

std::string configErrorOf(const std::string& yaml) {
  try {
    makeEnv(world(yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CrowdEnv, TheTaskIsAPureFunctionOfTheSeed) {
  auto a = makeEnv(world("humans: {count: 5}"));
  auto b = makeEnv(world("humans: {count: 5}"));
  const ResetResult ra = a->reset(7, {});
  const ResetResult rb = b->reset(7, {});
  EXPECT_EQ(ra.observation, rb.observation);
  ASSERT_EQ(a->crowd().agents().size(), 6u);
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_EQ(a->crowd().agents()[i].position, b->crowd().agents()[i].position);
  a->reset(8, {});
  EXPECT_NE(a->crowd().agents()[1].position, b->crowd().agents()[1].position);
  // CrowdNav's antipodal robot task and antipodal human goals.
  EXPECT_EQ(b->robotPose().y, -4.0);
  EXPECT_EQ(b->crowdEpisode().goal.y(), 4.0);
  for (std::size_t i = 1; i < 6; ++i)
    EXPECT_EQ(b->crowd().agents()[i].goal, -b->crowd().agents()[i].position);
}

TEST(CrowdEnv, TheDefaultActionSetIsCrowdNavsEightyOneAndEveryActionIsReachable) {
  auto env = makeEnv(world("humans: {count: 0}"));
  ASSERT_EQ(env->actionSpace().n, 81);
  const ResetResult start = env->reset(1, {});
  EXPECT_EQ(start.mask, ActionMask::all(81));
  // The last action: the top speed (v_pref) in the 16th heading, 337.5 degrees.
  const Eigen::Vector2d before(env->robotPose().x, env->robotPose().y);
  const StepResult s = env->step(80);
  EXPECT_EQ(s.mask, ActionMask::all(81));
  const Eigen::Vector2d moved = Eigen::Vector2d(env->robotPose().x, env->robotPose().y) - before;
  EXPECT_NEAR(moved.norm(), 0.25, 1e-12);
  EXPECT_NEAR(std::atan2(moved.y(), moved.x()), -M_PI / 8, 1e-12);
}

TEST(CrowdEnv, StraightLineReachesTheGoalOfAnEmptyFloorInTheFewestSteps) {
  auto env = makeEnv(world("humans: {count: 0}"));
  auto policy = makePolicy<StraightLinePolicy>(*env);
  const EpisodeRun run = runEpisode(*env, *policy, 1);
  EXPECT_EQ(run.outcome, Outcome::Success);
  // 8 m at 1 m/s, within 0.3 m: 31 steps of 0.25 s reach 7.75 m.
  EXPECT_EQ(run.steps, 31);
  const EpisodeMetrics m = env->episodeMetrics(true);
  EXPECT_NEAR(m.path_length, 7.75, 1e-9);
  EXPECT_NEAR(named(*&m, "navigation_time"), 7.75, 1e-12);
  EXPECT_TRUE(std::isnan(named(m, "min_separation")));
  EXPECT_EQ(named(m, "collision_human"), 0.0);
  EXPECT_EQ(env->crowdEpisode().robot_poses.size(), 32u);
}

TEST(CrowdEnv, AWallAcrossThePathIsAWallCollision) {
  auto env =
      makeEnv(world("humans: {count: 0}\n"
                    "walls: [{x_min: -2, y_min: -0.1, x_max: 2, y_max: 0.1}]\n"));
  auto policy = makePolicy<StraightLinePolicy>(*env);
  const EpisodeRun run = runEpisode(*env, *policy, 1);
  EXPECT_EQ(run.outcome, Outcome::Collision);
  EXPECT_EQ(env->crowdEpisode().collision, crowd::CollisionWith::Wall);
  const EpisodeMetrics m = env->episodeMetrics(false);
  EXPECT_EQ(named(m, "collision_wall"), 1.0);
  EXPECT_EQ(named(m, "collision_human"), 0.0);
  // The robot's disc touches the wall's face at y = -0.4 in step 15.
  EXPECT_EQ(run.steps, 15);
}

TEST(CrowdEnv, OutcomesAgreeWithTheRecordedTrajectories) {
  auto env = makeEnv(world("humans: {count: 5}"));
  auto policy = makePolicy<StraightLinePolicy>(*env);
  int collisions = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const EpisodeRun run = runEpisode(*env, *policy, seed);
    const crowd::CrowdEpisode& e = env->crowdEpisode();
    ASSERT_EQ(e.robot_poses.size(), static_cast<std::size_t>(run.steps) + 1);
    ASSERT_EQ(e.human_positions.size(), e.robot_poses.size() * 5);
    // The smallest separation over the episode, recomputed from the record.
    double smallest = 1e9, last = 1e9;
    for (int k = 0; k < run.steps; ++k) {
      const crowd::Vec2 r0(e.robot_poses[k].x, e.robot_poses[k].y);
      const crowd::Vec2 r1(e.robot_poses[k + 1].x, e.robot_poses[k + 1].y);
      double step_min = 1e9;
      for (int h = 0; h < 5; ++h)
        step_min = std::min(step_min, crowd::closestApproach(r0, r1, e.human_positions[k * 5 + h],
                                                             e.human_positions[(k + 1) * 5 + h]) -
                                          0.3 - e.human_radii[h]);
      smallest = std::min(smallest, step_min);
      last = step_min;
      if (k + 1 < run.steps) {
        EXPECT_GE(step_min, 0.0) << "seed " << seed << " step " << k;
      }
    }
    EXPECT_DOUBLE_EQ(named(env->episodeMetrics(false), "min_separation"), smallest);
    if (run.outcome == Outcome::Collision) {
      ++collisions;
      EXPECT_LT(last, 0.0);
      EXPECT_EQ(e.collision, crowd::CollisionWith::Human);
    } else {
      EXPECT_GE(last, 0.0);
    }
  }
  // Blind to invisible-robot-ignoring humans, the straight line often collides.
  EXPECT_GT(collisions, 5);
}

TEST(CrowdEnv, OrcaAndDwaBeatTheStraightLineInCircleCrossing) {
  // The 61 actions these thresholds were measured with (the default is 81).
  auto env = makeEnv(world("humans: {count: 5}\nactions: {headings: 12}"));
  auto straight = makePolicy<StraightLinePolicy>(*env);
  auto orca = makePolicy<OrcaRobotPolicy>(*env);
  auto dwa = makePolicy<DwaRobotPolicy>(*env);
  int s_straight = 0, s_orca = 0, s_dwa = 0;
  for (std::uint64_t seed = 100; seed < 160; ++seed) {
    s_straight += runEpisode(*env, *straight, seed).outcome == Outcome::Success;
    s_orca += runEpisode(*env, *orca, seed).outcome == Outcome::Success;
    s_dwa += runEpisode(*env, *dwa, seed).outcome == Outcome::Success;
  }
  EXPECT_GT(s_orca, s_straight);
  EXPECT_GT(s_dwa, s_straight);
  EXPECT_GE(s_dwa, 48) << "of 60";
}

TEST(CrowdEnv, NoAgentStartsOrAimsIntoAWall) {
  // Walls across the circle: every start and goal keeps its radius from them.
  auto env = makeEnv(
      world("humans: {count: 8}\n"
            "walls: [{x_min: -4, y_min: 1, x_max: -1, y_max: 1.5}, {x_min: 1, y_min: -2, x_max: 4, "
            "y_max: -1.5}]\n"));
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    env->reset(seed, {});
    const crowd::WallIndex index(env->crowdEpisode().walls, 1.0);
    for (const crowd::Agent& a : env->crowd().agents()) {
      EXPECT_GE(index.segmentDistance(a.position, a.position, 10.0), a.radius) << seed;
      EXPECT_GE(index.segmentDistance(a.goal, a.goal, 10.0), a.radius) << seed;
    }
  }
  // The antipodal robot start inside a wall is a ConfigError naming robot.
  const std::string blocked =
      configErrorOf("walls: [{x_min: -1, y_min: -4.2, x_max: 1, y_max: -3.8}]");
  EXPECT_NE(blocked.find("robot"), std::string::npos) << blocked;
  EXPECT_NE(blocked.find("antipodal"), std::string::npos) << blocked;
}

TEST(CrowdEnv, MapCrossingOnARealMapKeepsEveryoneInTheFreeSpace) {
  const std::string map = std::string(QPLAN_SHARED_DATA_DIR) + "/movingai/room-32-32-4.map";
  auto env = makeEnv(world("scenario: map_crossing\nmap: " + map +
                           "\nrobot: {radius: 0.2, min_start_goal_distance: 3}\n"
                           "humans: {count: 10, radius_min: 0.2, radius_max: 0.25}\n"));
  auto dwa = makePolicy<DwaRobotPolicy>(*env);
  int successes = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const EpisodeRun run = runEpisode(*env, *dwa, seed);
    successes += run.outcome == Outcome::Success;
    const crowd::CrowdEpisode& e = env->crowdEpisode();
    // The map's cells as boxes plus the one-cell frame: 32 x 32 cells of 1 m.
    const crowd::WallIndex index(e.walls, 2.0);
    EXPECT_TRUE(index.contains({-0.5, 10.0}));  // the frame
    EXPECT_TRUE(index.contains({32.5, 10.0}));
    for (std::size_t h = 0; h < e.human_radii.size(); ++h)
      EXPECT_GE(index.segmentDistance(e.human_positions[h], e.human_positions[h], 5.0),
                e.human_radii[h])
          << "seed " << seed << " human " << h;
    const crowd::Vec2 start(e.robot_poses[0].x, e.robot_poses[0].y);
    EXPECT_GE(index.segmentDistance(start, e.goal, 5.0), 0.2) << "line of sight, seed " << seed;
  }
  EXPECT_GE(successes, 16) << "of 20";
}

TEST(CrowdEnv, ARespawnedHumanStartsAfreshAndTheRecordSaysWhereTheOldOneEnded) {
  // A slow robot keeps the episode running while the humans cross and arrive.
  auto env =
      makeEnv(world("humans: {count: 5, respawn_on_arrival: true, start_noise: positive}\n"
                    "robot: {preferred_speed: 0.1}\ntime_limit: 30"));
  auto policy = makePolicy<StraightLinePolicy>(*env);
  Rng rng(0);
  std::size_t respawns = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    ResetResult start = env->reset(seed, {});
    Eigen::VectorXd obs = start.observation;
    std::vector<crowd::Vec2> goals;
    for (;;) {
      goals.clear();
      for (std::size_t i = 1; i < env->crowd().agents().size(); ++i)
        goals.push_back(env->crowd().agents()[i].goal);
      const std::size_t before = env->crowdEpisode().human_respawns.size();
      const StepResult s = env->step(policy->act(obs, start.mask, ActMode::Greedy, rng));
      const crowd::CrowdEpisode& e = env->crowdEpisode();
      for (std::size_t k = before; k < e.human_respawns.size(); ++k) {
        const crowd::HumanRespawn& r = e.human_respawns[k];
        const crowd::Agent& fresh = env->crowd().agents()[static_cast<std::size_t>(r.human) + 1];
        const std::size_t n = e.human_radii.size(), row = static_cast<std::size_t>(r.row);
        ASSERT_EQ(row + 1, e.robot_poses.size());
        // The old human ended this step on its goal; the new one starts in
        // the dump's row, at rest, bound for its antipode, on the circle
        // plus CrowdNav++'s noise of [0, 2) m per axis.
        EXPECT_LT((r.before - goals[static_cast<std::size_t>(r.human)]).norm(),
                  e.human_radii[static_cast<std::size_t>(r.human)]);
        EXPECT_EQ(e.human_positions[row * n + static_cast<std::size_t>(r.human)], fresh.position);
        EXPECT_EQ(fresh.goal, -fresh.position);
        EXPECT_EQ(fresh.velocity, crowd::Vec2(0.0, 0.0));
        EXPECT_GE(fresh.position.norm(), 4.0 - 1e-9 - 2.0 * std::sqrt(2.0));
        EXPECT_LE(fresh.position.norm(), 4.0 + 2.0 * std::sqrt(2.0));
        ++respawns;
      }
      if (s.terminated || s.truncated) break;
      obs = s.observation;
    }
  }
  EXPECT_GT(respawns, 5u);
}

TEST(CrowdEnv, TheStartNoiseIsCentredOrPositiveAsConfigured) {
  // Circle points average to the centre; CrowdNav++'s positive noise of
  // U[0, 2) m per axis moves the average to (1, 1).
  for (const std::string noise : {"centred", "positive"}) {
    auto env = makeEnv(world("circle_radius: 6\nhumans: {count: 5, start_noise: " + noise + "}"));
    crowd::Vec2 sum(0.0, 0.0);
    int n = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      env->reset(seed, {});
      for (std::size_t i = 1; i < env->crowd().agents().size(); ++i, ++n)
        sum += env->crowd().agents()[i].position;
    }
    const crowd::Vec2 mean = sum / n;
    const double expected = noise == "positive" ? 1.0 : 0.0;
    EXPECT_NEAR(mean.x(), expected, 0.4) << noise;
    EXPECT_NEAR(mean.y(), expected, 0.4) << noise;
  }
}

TEST(CrowdEnv, DrawnMaxSpeedsLetHumansAvoidAboveTheirCap) {
  auto env = makeEnv(
      world("humans: {count: 5, speed_min: 0.5, speed_max: 1.5, speed_cap: 1, max_speed: drawn}"));
  int above_cap = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    env->reset(seed, {});
    for (std::size_t i = 1; i < env->crowd().agents().size(); ++i) {
      const crowd::Agent& h = env->crowd().agents()[i];
      EXPECT_LE(h.preferred_speed, 1.0);
      EXPECT_GE(h.max_speed, 0.5);
      EXPECT_LE(h.max_speed, 1.5);
      EXPECT_EQ(crowd::speedLimit(h), std::max(h.max_speed, h.preferred_speed));
      above_cap += h.max_speed > 1.0 ? 1 : 0;
    }
  }
  EXPECT_GT(above_cap, 10);
  auto capped = makeEnv(world("humans: {count: 5, speed_min: 0.5, speed_max: 1.5, speed_cap: 1}"));
  capped->reset(0, {});
  for (std::size_t i = 1; i < capped->crowd().agents().size(); ++i)
    EXPECT_EQ(crowd::speedLimit(capped->crowd().agents()[i]),
              capped->crowd().agents()[i].preferred_speed);
}

TEST(CrowdEnv, UniformPlacementKeepsToItsSquare) {
  auto env =
      makeEnv(world("humans: {count: 5}\nrobot: {placement: uniform, placement_half_width: 2, "
                    "min_start_goal_distance: 3}"));
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    env->reset(seed, {});
    const crowd::Vec2 start(env->robotPose().x, env->robotPose().y);
    const crowd::Vec2 goal = env->crowdEpisode().goal;
    EXPECT_LE(start.cwiseAbs().maxCoeff(), 2.0);
    EXPECT_LE(goal.cwiseAbs().maxCoeff(), 2.0);
    EXPECT_GE((goal - start).norm(), 3.0);
  }
}

std::unique_ptr<OrcaRobotPolicy> orcaRobot(const Environment& env, const std::string& yaml) {
  auto p = std::make_unique<OrcaRobotPolicy>();
  Params params = parseConfig(yaml, "policy");
  PolicyContext context{env.observationSpace(), env.actionSpace(), 1, &env};
  p->configure(params, context);
  return p;
}

TEST(CrowdEnv, AnExtrapolatingOrcaRobotKeepsTheHumansItCanNoLongerSee) {
  // Linear humans walk at a constant velocity (short of their goals within
  // 11 s), so a belief moved on at the last seen velocity is the truth: once
  // it has seen everyone, the extrapolating robot of sensing range 4 acts
  // like one that sees everything.
  // The 61 actions its coverage counts were measured with (the default is 81).
  auto env =
      makeEnv(world("circle_radius: 6\ntime_limit: 11\nhumans: {count: 8, model: linear}\nactions: "
                    "{headings: 12}"));
  auto everything = orcaRobot(*env, "{}");
  auto extrapolating = orcaRobot(*env, "{sensing_range: 4, out_of_range: extrapolate}");
  // And memory matters: at 1 m, humans that just passed are still near.
  auto near_extrapolating = orcaRobot(*env, "{sensing_range: 1, out_of_range: extrapolate}");
  auto near_forgetting = orcaRobot(*env, "{sensing_range: 1}");
  Rng rng(0);
  int compared = 0, forgetting_differs = 0, unseen_at_some_step = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const ResetResult start = env->reset(seed, {});
    std::vector<char> seen(8, 0);
    Eigen::VectorXd obs = start.observation;
    for (;;) {
      const auto& agents = env->crowd().agents();
      bool all_seen = true, one_unseen_now = false;
      for (std::size_t h = 1; h < agents.size(); ++h) {
        const double gap =
            (agents[h].position - agents[0].position).norm() - agents[h].radius - agents[0].radius;
        seen[h - 1] |= gap <= 4.0 ? 1 : 0;
        all_seen = all_seen && seen[h - 1];
        one_unseen_now = one_unseen_now || gap > 4.0;
      }
      const int a_all = everything->act(obs, start.mask, ActMode::Greedy, rng);
      const int a_extrapolating = extrapolating->act(obs, start.mask, ActMode::Greedy, rng);
      // A second call in the same step moves no belief on.
      EXPECT_EQ(extrapolating->act(obs, start.mask, ActMode::Greedy, rng), a_extrapolating);
      const int a_near_extrapolating =
          near_extrapolating->act(obs, start.mask, ActMode::Greedy, rng);
      const int a_near_forgetting = near_forgetting->act(obs, start.mask, ActMode::Greedy, rng);
      // Nothing is remembered across episodes: at the start both see alike.
      if (env->crowdEpisode().robot_poses.size() == 1) {
        EXPECT_EQ(a_near_extrapolating, a_near_forgetting) << "seed " << seed;
      }
      forgetting_differs += a_near_extrapolating != a_near_forgetting ? 1 : 0;
      if (all_seen && one_unseen_now) {
        ++compared;
        EXPECT_EQ(a_extrapolating, a_all) << "seed " << seed;
      }
      unseen_at_some_step += one_unseen_now ? 1 : 0;
      const StepResult s = env->step(a_all);
      if (s.terminated || s.truncated) break;
      obs = s.observation;
    }
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(forgetting_differs, 0);
  EXPECT_GT(unseen_at_some_step, compared);
}

TEST(CrowdEnv, BadInputIsAConfigErrorNamingTheKey) {
  EXPECT_NE(configErrorOf("robot: {placement_half_width: 3}").find("placement: uniform"),
            std::string::npos);  // with the antipodal default
  EXPECT_NE(configErrorOf("scenario: square_crossing\nhumans: {start_noise: positive}")
                .find("start_noise"),
            std::string::npos);
  const std::string tight = configErrorOf(
      "robot: {placement: uniform, placement_half_width: 1, min_start_goal_distance: 3}");
  EXPECT_NE(tight.find("robot.placement_half_width"), std::string::npos) << tight;
  const std::string both =
      configErrorOf("humans: {respawn_on_arrival: true, goal_change_on_arrival: true}");
  EXPECT_NE(both.find("respawn_on_arrival"), std::string::npos) << both;
  EXPECT_NE(both.find("at most one of"), std::string::npos) << both;
  EXPECT_NE(configErrorOf("humans: {start_noise: gaussian}").find("start_noise"),
            std::string::npos);
  EXPECT_NE(configErrorOf("humans: {max_speed: fast}").find("max_speed"), std::string::npos);
  EXPECT_NE(configErrorOf("robot: {placement_half_width: -1}").find("placement_half_width"),
            std::string::npos);
  EXPECT_NE(configErrorOf("scenario: spiral").find("scenario"), std::string::npos);
  EXPECT_NE(configErrorOf("humans: {model: rvo}").find("unknown motion model 'rvo'"),
            std::string::npos);
  EXPECT_NE(configErrorOf("robot: {kinematics: car}").find("kinematics"), std::string::npos);
  EXPECT_NE(configErrorOf("dt: 0").find("dt"), std::string::npos);
  EXPECT_NE(configErrorOf("humans: {radius_min: -1}").find("radius_min"), std::string::npos);
  EXPECT_NE(configErrorOf("humans: {speed_min: 1, speed_max: 0.5}").find("speed_max"),
            std::string::npos);
  const std::string too_many = configErrorOf("actions: {speeds: 5, headings: 52}");
  EXPECT_NE(too_many.find("actions.headings"), std::string::npos) << too_many;
  EXPECT_NE(too_many.find("261 actions, more than the 256"), std::string::npos) << too_many;
  EXPECT_NE(configErrorOf("scenario: map_crossing").find("needs a `map`"), std::string::npos);
  // A map without two free points that far apart names the map.
  const std::string map = std::string(QPLAN_SHARED_DATA_DIR) + "/movingai/empty-16-16.map";
  const std::string far = configErrorOf("scenario: map_crossing\nmap: " + map +
                                        "\nrobot: {min_start_goal_distance: 40}");
  EXPECT_NE(far.find("no start and goal"), std::string::npos) << far;
  EXPECT_NE(far.find("empty-16-16.map"), std::string::npos) << far;
  // More humans than fit: bounded tries, then a clear error, never a hang.
  const std::string crowded = configErrorOf("circle_radius: 1\nhumans: {count: 200}");
  EXPECT_NE(crowded.find("200 humans do not fit"), std::string::npos) << crowded;
}

}  // namespace
}  // namespace qplan::plugins

namespace qplan::plugins {
namespace {

// predictStep is step() with the humans moved on at constant velocity: for
// constant-velocity humans (after their first step, once they have a
// velocity) it is the step itself, up to the rounding of the linear model's
// heading (recomputed towards the goal every step), and it changes nothing.
TEST(CrowdEnv, APredictedStepOfConstantVelocityHumansIsTheStepItself) {
  auto env = makeEnv(world("time_limit: 7\nhumans: {count: 5, model: linear}"));
  auto twin = makeEnv(world("time_limit: 7\nhumans: {count: 5, model: linear}"));
  auto dwa = makePolicy<DwaRobotPolicy>(*env);
  Eigen::VectorXd predicted(env->observationSpace().dim());
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    ResetResult start = env->reset(seed, {});
    twin->reset(seed, {});
    Eigen::VectorXd obs = start.observation;
    Rng rng(0);
    for (int step = 0;; ++step) {
      const int a = dwa->act(obs, start.mask, ActMode::Greedy, rng);
      crowd::PredictedStep p{};
      for (int other : {0, 80, a}) p = env->predictStep(other, predicted);  // `a` last
      std::vector<crowd::Vec2> velocities;
      for (const auto& agent : env->crowd().agents()) velocities.push_back(agent.velocity);
      const StepResult s = env->step(a);
      const StepResult t = twin->step(a);  // never asked to predict
      ASSERT_EQ(s.observation, t.observation) << "predictStep changed the episode";
      ASSERT_EQ(s.reward, t.reward);
      // Compared while every human kept its velocity (not when one slows
      // down on reaching its goal).
      bool constant = true;
      for (std::size_t i = 1; i < velocities.size(); ++i)
        constant = constant && (env->crowd().agents()[i].velocity - velocities[i]).norm() < 1e-9;
      if (step > 0 && constant && s.outcome != Outcome::Truncated) {
        EXPECT_LT((predicted - s.observation).cwiseAbs().maxCoeff(), 1e-9)
            << "seed " << seed << " step " << step;
        EXPECT_NEAR(p.reward, s.reward, 1e-12) << "seed " << seed << " step " << step;
        EXPECT_EQ(p.outcome, s.outcome) << "seed " << seed << " step " << step;
        ++compared;
      }
      if (s.terminated || s.truncated) break;
      obs = s.observation;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_THROW(env->predictStep(0, predicted), std::logic_error) << "no running episode";
  env->reset(1, {});
  EXPECT_THROW(env->predictStep(81, predicted), std::out_of_range);
}

}  // namespace
}  // namespace qplan::plugins
