// value_lookahead in crowd_env, linked directly: the look-ahead it acts by,
// TD learning, weights and checkpoints, and what it refuses.
#include <gtest/gtest.h>

#include <cmath>

#include "agent_states.hpp"
#include "crowd_env.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/temp_dir.hpp"
#include "value_lookahead.hpp"

namespace qplan::plugins {
namespace {

std::unique_ptr<CrowdEnv> makeEnv(const std::string& yaml) {
  auto sensor = std::make_unique<AgentStatesSensor>();
  Params sensor_params("sensor");
  sensor->configure(sensor_params);
  auto env = std::make_unique<CrowdEnv>();
  Params params = parseConfig(yaml, "test");
  env->configure(params, adoptInProcess<Sensor>(std::move(sensor)));
  return env;
}

std::unique_ptr<ValueLookahead> makePolicy(const Environment* env, const std::string& yaml,
                                           const BoxSpace& space, const DiscreteSpace& actions,
                                           std::uint64_t seed = 1) {
  auto p = std::make_unique<ValueLookahead>();
  Params params = parseConfig(yaml, "policy");
  PolicyContext context{space, actions, seed, env};
  p->configure(params, context);
  return p;
}

std::unique_ptr<ValueLookahead> makePolicy(const CrowdEnv& env, const std::string& yaml = "{}",
                                           std::uint64_t seed = 1) {
  return makePolicy(&env, yaml, env.observationSpace(), env.actionSpace(), seed);
}

TEST(ValueLookahead, GreedyIsTheBestPredictedRewardPlusDiscountedValue) {
  auto env = makeEnv("humans: {count: 5}");
  auto policy = makePolicy(*env, "hidden: [16, 8]");
  EXPECT_DOUBLE_EQ(policy->discount(), std::pow(0.9, 0.25 * 1.0));
  Rng rng(0);
  ResetResult start = env->reset(3, {});
  Eigen::VectorXd obs = start.observation, next(obs.size());
  for (int step = 0; step < 30; ++step) {
    int best = -1;
    double best_q = 0.0;
    for (int a = 0; a < 81; ++a) {
      const crowd::PredictedStep p = env->predictStep(a, next);
      const bool ends = p.outcome == Outcome::Success || p.outcome == Outcome::Collision;
      const double q = p.reward + (ends ? 0.0 : policy->discount() * policy->value(next));
      if (best < 0 || q > best_q) {
        best = a;
        best_q = q;
      }
    }
    ASSERT_EQ(policy->act(obs, start.mask, ActMode::Greedy, rng), best) << "step " << step;
    const StepResult s = env->step(best);
    if (s.terminated || s.truncated) break;
    obs = s.observation;
  }
  // A mask is honoured: with one action left, it is chosen, greedy or not.
  const ResetResult again = env->reset(4, {});
  ActionMask only = ActionMask::fromBits(81, 0);
  only.set(77, true);
  EXPECT_EQ(policy->act(again.observation, only, ActMode::Greedy, rng), 77);
  EXPECT_EQ(policy->act(again.observation, only, ActMode::Explore, rng), 77);
}

TEST(ValueLookahead, TdLearningFitsTheTargetsAndCopiesTheTargetNetwork) {
  auto env = makeEnv("humans: {count: 2}");
  auto policy = makePolicy(*env, "hidden: [8]\ntarget_update_period: 1000\nlr: 0.01");
  const int dim = env->observationSpace().dim();
  Batch batch;
  batch.resize(dim, 4);
  Rng rng(5);
  for (int i = 0; i < 4; ++i) {
    for (int d = 0; d < dim; ++d) {
      batch.observations(d, i) = rng.uniform01() - 0.5;
      batch.next_observations(d, i) = rng.uniform01() - 0.5;
    }
    batch.actions(i) = 0;
    batch.rewards(i) = i == 0 ? 1.0 : 0.0;
    batch.terminated(i) = i == 0 ? 1.0 : 0.0;
    batch.weights(i) = 1.0;
    batch.next_masks[static_cast<std::size_t>(i)] = ActionMask::all(81);
  }
  Eigen::VectorXd td(4);
  double first = policy->learn(batch, td).loss, last = first;
  for (int k = 0; k < 300; ++k) last = policy->learn(batch, td).loss;
  EXPECT_LT(last, 0.05 * first) << first << " -> " << last;
  // The terminated sample's target is its reward alone.
  EXPECT_NEAR(policy->value(batch.observations.col(0)), 1.0, 0.05);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::isfinite(td(i)));
}

TEST(ValueLookahead, WeightsAndCheckpointsRoundTrip) {
  const TempDir dir("qplan_value_lookahead");
  auto env = makeEnv("humans: {count: 3}");
  auto a = makePolicy(*env, "hidden: [8]", 1);
  auto b = makePolicy(*env, "hidden: [8]", 2);
  const ResetResult start = env->reset(1, {});
  EXPECT_NE(a->value(start.observation), b->value(start.observation)) << "the seed initialises";
  a->save(dir.file("w.qpw"));
  b->load(dir.file("w.qpw"));
  EXPECT_EQ(a->value(start.observation), b->value(start.observation));
  a->saveCheckpoint(dir.file("c.state"));
  auto c = makePolicy(*env, "hidden: [8]", 3);
  c->loadCheckpoint(dir.file("c.state"));
  EXPECT_EQ(a->value(start.observation), c->value(start.observation));
  auto other = makePolicy(*env, "hidden: [9]", 1);
  EXPECT_THROW(other->load(dir.file("w.qpw")), FileFormatError);
  EXPECT_THROW(other->loadCheckpoint(dir.file("c.state")), FileFormatError);
}

TEST(ValueLookahead, RefusesAWorldWithoutACrowdAndBadParams) {
  auto env = makeEnv("humans: {count: 1}");
  try {
    makePolicy(nullptr, "{}", env->observationSpace(), env->actionSpace());
    FAIL() << "configured without a crowd world";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("value_lookahead"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("crowd world"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makePolicy(*env, "hidden: [0]"), ConfigError);
  EXPECT_THROW(makePolicy(*env, "gamma: 1.5"), ConfigError);
  EXPECT_THROW(makePolicy(*env, "activation: swish"), ConfigError);
  DiscreteSpace fewer = env->actionSpace();
  fewer.n = 61;
  EXPECT_THROW(makePolicy(env.get(), "{}", env->observationSpace(), fewer), ConfigError);
}

}  // namespace
}  // namespace qplan::plugins
