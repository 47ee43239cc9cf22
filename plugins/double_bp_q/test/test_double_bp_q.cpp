// The Double BP Q learner (docs/paper-mapping.md §4-6): masked argmax, Double-DQN targets,
// the exploitation schedule, target copies, learning, allocation-free
// learn(), and the weights file round trip and its failure modes.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "double_bp_q.hpp"
#include "double_bp_q_test_support.hpp"
#include "double_q_target.hpp"
#include "qplan/errors.hpp"
#include "qplan/exploration.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// maskedArgmax / doubleQTargets
// ---------------------------------------------------------------------------

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

TEST(MaskedArgmax, PicksHighestAllowedLowestIndexOnTies) {
  const ActionMask all = ActionMask::all(3);
  EXPECT_EQ(maskedArgmax(vec({1, 3, 2}), all), 1);
  EXPECT_EQ(maskedArgmax(vec({1, 3, 3}), all), 1);  // tie 1 vs 2 -> 1
  EXPECT_EQ(maskedArgmax(vec({5, 5, 5}), all), 0);
  EXPECT_EQ(maskedArgmax(vec({-3, -1, -2}), all), 1);
  // Mask respected: the best value (index 1) is not allowed.
  EXPECT_EQ(maskedArgmax(vec({1, 3, 2}), ActionMask::fromBits(3, 0b101)), 2);
  EXPECT_EQ(maskedArgmax(vec({-3, -1, -2}), ActionMask::fromBits(3, 0b101)), 2);
  EXPECT_EQ(maskedArgmax(vec({2, 9, 2}), ActionMask::fromBits(3, 0b101)), 0);  // tie -> 0
  EXPECT_EQ(maskedArgmax(vec({1, 3, 2}), ActionMask::fromBits(3, 0b100)), 2);
  // An allowed action wins even at −inf.
  EXPECT_EQ(maskedArgmax(vec({-kInf, 0, 0}), ActionMask::fromBits(3, 0b001)), 0);
  // Nothing allowed.
  EXPECT_EQ(maskedArgmax(vec({1, 2, 3}), ActionMask::fromBits(3, 0)), -1);
}

TEST(DoubleQTargets, HandMadeBatch) {
  // Columns are samples; rows are actions. γ = 0.9.
  Eigen::MatrixXd eval_next(3, 5), target_next(3, 5);
  // s0: terminal — y = r whatever the next values are.
  eval_next.col(0) << 100, 200, 300;
  target_next.col(0) << 100, 200, 300;
  // s1: eval argmax is a2 (5); target values are (30, 20, 10): y uses the
  // target's value at the eval's argmax, 20 — not the target's max 30, nor
  // the eval's own 5.  y = 0.5 + 0.9·20 = 18.5
  eval_next.col(1) << 1, 5, 2;
  target_next.col(1) << 30, 20, 10;
  // s2: same values, mask {a1, a3}: eval argmax among them is a3 (2 > 1),
  // so y = −1 + 0.9·10 = 8.
  eval_next.col(2) << 1, 5, 2;
  target_next.col(2) << 30, 20, 10;
  // s3: no legal next action: treated as terminal, y = r = 2.
  eval_next.col(3) << 1, 5, 2;
  target_next.col(3) << 30, 20, 10;
  // s4: eval tie between a1 and a2 -> a1; y = 0 + 0.9·(−4) = −3.6.
  eval_next.col(4) << 4, 4, 1;
  target_next.col(4) << -4, 7, 7;
  const Eigen::VectorXd rewards = vec({1.0, 0.5, -1.0, 2.0, 0.0});
  const Eigen::VectorXd terminated = vec({1, 0, 0, 0, 0});
  const std::vector<ActionMask> masks = {ActionMask::all(3), ActionMask::all(3),
                                         ActionMask::fromBits(3, 0b101), ActionMask::fromBits(3, 0),
                                         ActionMask::all(3)};
  Eigen::VectorXd y = Eigen::VectorXd::Constant(6, 99.0);
  doubleQTargets(eval_next, target_next, rewards, terminated, masks, 0.9, 5, y);
  EXPECT_DOUBLE_EQ(y(0), 1.0);
  EXPECT_DOUBLE_EQ(y(1), 18.5);
  EXPECT_DOUBLE_EQ(y(2), 8.0);
  EXPECT_DOUBLE_EQ(y(3), 2.0);
  EXPECT_DOUBLE_EQ(y(4), -3.6);
  EXPECT_DOUBLE_EQ(y(5), 99.0);  // only the first n entries are written
  // n smaller than the matrices: only those samples.
  Eigen::VectorXd y2 = Eigen::VectorXd::Zero(5);
  doubleQTargets(eval_next, target_next, rewards, terminated, masks, 0.5, 2, y2);
  EXPECT_DOUBLE_EQ(y2(1), 0.5 + 0.5 * 20);
  EXPECT_DOUBLE_EQ(y2(2), 0.0);
}

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

using dbq_test::context;
using dbq_test::makeBatch;
using dbq_test::makePolicy;

Params epsilonParams(double start, double end, double increment) {
  Params p("policy");
  p.child("epsilon", true).set("start", start).set("end", end).set("increment", increment);
  return p;
}

Eigen::VectorXd forwardOne(const Mlp& net, const Eigen::VectorXd& x) {
  Mlp::Workspace ws;
  net.reserve(ws, 1);
  net.forward(x, 1, ws);
  return net.output(ws, 1).col(0);
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "qplan_test_double_bp_q_" + std::to_string(getpid()) + "_" + name;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// ---------------------------------------------------------------------------
// configure
// ---------------------------------------------------------------------------

TEST(DoubleBpQConfigure, DefaultArchitectureAndWrittenBackParams) {
  Params p("policy");
  auto policy = makePolicy(p);
  EXPECT_EQ(policy->evalNetwork().sizes(), (std::vector<int>{5, 13, 3}));
  // (5 + 1)·13 + (13 + 1)·3 = 78 + 42 = 120 parameters.
  EXPECT_EQ(policy->evalNetwork().parameterCount(), 120u);
  EXPECT_EQ(policy->targetNetwork().parameters(), policy->evalNetwork().parameters());
  EXPECT_EQ(policy->learnCalls(), 0);
  EXPECT_DOUBLE_EQ(policy->exploitationRate(), 0.0);
  EXPECT_EQ(p.getIntList("hidden"), (std::vector<std::int64_t>{13}));
  EXPECT_EQ(p.getString("activation"), "tanh");
  EXPECT_EQ(p.getString("optimizer"), "adam");
  EXPECT_DOUBLE_EQ(p.getDouble("lr"), 0.001);
  EXPECT_DOUBLE_EQ(p.getDouble("gamma"), 0.95);
  // Defaults are written back under the self-explaining names.
  EXPECT_EQ(p.getInt("target_update_period"), 20);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("start"), 0.0);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("end"), 0.95);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("increment_per_learn_call"), 0.001);
  EXPECT_FALSE(p.has("replace_size") || p.has("epsilon"));
  const PolicySpecs specs = policy->specs();
  EXPECT_TRUE(specs.supports_masks && specs.needs_weights);
  EXPECT_EQ(specs.kernel_instruction_set, denseKernelIsa());  // what run.json records
  ASSERT_EQ(learnerOf(*policy), static_cast<Learner*>(policy.get()));
  const LearnerSpecs learns = learnerOf(*policy)->learnerSpecs();
  EXPECT_TRUE(learns.uses_replay && learns.uses_importance_weights &&
              learns.random_initialisation && learns.resumable);
  std::vector<ProgressValue> progress;
  policy->progress(progress);
  ASSERT_EQ(progress.size(), 1u);
  EXPECT_EQ(progress[0].name, "exploitation_rate");
  EXPECT_EQ(progress[0].value, policy->exploitationRate());
}

TEST(DoubleBpQConfigure, SeedDeterminesInitialisation) {
  auto a = makePolicy(Params("p"), 7);
  auto b = makePolicy(Params("p"), 7);
  auto c = makePolicy(Params("p"), 8);
  EXPECT_EQ(a->evalNetwork().parameters(), b->evalNetwork().parameters());
  EXPECT_NE(a->evalNetwork().parameters(), c->evalNetwork().parameters());
  // PyTorch-style bounds: first layer within 1/√5, second within 1/√13.
  const Eigen::VectorXd& w = a->evalNetwork().parameters();
  EXPECT_LE(w.head(78).cwiseAbs().maxCoeff(), 1.0 / std::sqrt(5.0));
  EXPECT_LE(w.tail(42).cwiseAbs().maxCoeff(), 1.0 / std::sqrt(13.0));
  EXPECT_GT(w.head(78).cwiseAbs().maxCoeff(), 0.3);  // and not all tiny
}

TEST(DoubleBpQConfigure, HiddenLayersAndActivation) {
  Params p("p");
  p.set("hidden", std::vector<std::int64_t>{8, 4}).set("activation", "relu");
  auto policy = makePolicy(p);
  EXPECT_EQ(policy->evalNetwork().sizes(), (std::vector<int>{5, 8, 4, 3}));
  EXPECT_EQ(policy->evalNetwork().activation(), Activation::Relu);
  // 6·8 + 9·4 + 5·3 = 48 + 36 + 15
  EXPECT_EQ(policy->evalNetwork().parameterCount(), 99u);
}

void expectPolicyConfigError(Params p, const std::string& key) {
  DoubleBpQ policy;
  try {
    policy.configure(p, context());
    ADD_FAILURE() << "no ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(DoubleBpQConfigure, BadParams) {
  expectPolicyConfigError(Params("p").set("hidden", std::vector<std::int64_t>{0}), "hidden");
  expectPolicyConfigError(Params("p").set("hidden", std::vector<std::int64_t>{13, 5000}), "hidden");
  expectPolicyConfigError(Params("p").set("activation", "swish"), "activation");
  expectPolicyConfigError(Params("p").set("optimizer", "lbfgs"), "optimizer");
  expectPolicyConfigError(Params("p").set("lr", 0.0), "lr");
  expectPolicyConfigError(Params("p").set("gamma", 1.5), "gamma");
  expectPolicyConfigError(Params("p").set("replace_size", 0), "replace_size");
  expectPolicyConfigError(Params("p").set("target_update_period", 0), "target_update_period");
  expectPolicyConfigError(epsilonParams(0.5, 0.2, 0.001), "epsilon.end");
  expectPolicyConfigError(epsilonParams(-0.1, 0.9, 0.001), "epsilon.start");
}

// ---------------------------------------------------------------------------
// act()
// ---------------------------------------------------------------------------

TEST(DoubleBpQAct, GreedyIsDeterministicRespectsMaskAndDrawsNothing) {
  auto policy = makePolicy();
  Rng obs_rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd obs(5);
    for (int k = 0; k < 5; ++k) obs(k) = obs_rng.uniform01();
    const Eigen::VectorXd q = policy->qValues(obs);
    for (std::uint64_t bits = 1; bits < 8; ++bits) {
      const ActionMask mask = ActionMask::fromBits(3, bits);
      Rng rng(42), untouched(42);
      const int a = policy->act(obs, mask, ActMode::Greedy, rng);
      EXPECT_TRUE(mask.allowed(a));
      EXPECT_EQ(a, maskedArgmax(q, mask));
      EXPECT_EQ(policy->act(obs, mask, ActMode::Greedy, rng), a);
      EXPECT_EQ(rng.nextU64(), untouched.nextU64()) << "Greedy drew from the rng";
      // The chosen action has the highest allowed Q value.
      for (int b = 0; b < 3; ++b) {
        if (mask.allowed(b)) {
          EXPECT_GE(q(a), q(b));
        }
      }
    }
  }
  Rng rng(1);
  EXPECT_THROW(
      policy->act(Eigen::VectorXd::Zero(5), ActionMask::fromBits(3, 0), ActMode::Greedy, rng),
      std::logic_error);
}

TEST(DoubleBpQAct, QValuesAreTheEvalNetworkOutput) {
  auto policy = makePolicy();
  const Eigen::VectorXd obs = vec({0.1, 0.2, 0.3, 0.4, 0.5});
  EXPECT_EQ(policy->qValues(obs), forwardOne(policy->evalNetwork(), obs));
}

double chiSquare(const std::vector<int>& counts, double expected) {
  double chi = 0.0;
  for (int c : counts) chi += (c - expected) * (c - expected) / expected;
  return chi;
}

TEST(DoubleBpQAct, ExploreWithExploitationZeroIsUniformOverAllowed) {
  auto policy = makePolicy(epsilonParams(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(policy->exploitationRate(), 0.0);
  const Eigen::VectorXd obs = vec({0.3, 0.1, 0.9, 0.5, 0.5});
  Rng rng(2024);
  std::vector<int> all(3, 0);
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++all[policy->act(obs, ActionMask::all(3), ActMode::Explore, rng)];
  // χ² with 2 degrees of freedom: 13.8 is the 0.1% critical value.
  EXPECT_LT(chiSquare(all, n / 3.0), 13.8) << all[0] << " " << all[1] << " " << all[2];
  std::vector<int> two(3, 0);
  for (int i = 0; i < n; ++i)
    ++two[policy->act(obs, ActionMask::fromBits(3, 0b101), ActMode::Explore, rng)];
  EXPECT_EQ(two[1], 0);
  EXPECT_LT(chiSquare({two[0], two[2]}, n / 2.0), 10.8);  // 1 dof, 0.1%
  std::vector<int> one(3, 0);
  for (int i = 0; i < 1000; ++i)
    ++one[policy->act(obs, ActionMask::fromBits(3, 0b010), ActMode::Explore, rng)];
  EXPECT_EQ(one[1], 1000);
}

TEST(DoubleBpQAct, ExploreMixesGreedyAndRandomByTheRate) {
  const Eigen::VectorXd obs = vec({0.3, 0.1, 0.9, 0.5, 0.5});
  // Rate 1: always the greedy action.
  auto greedy = makePolicy(epsilonParams(1.0, 1.0, 0.0));
  Rng g(5);
  const int best = greedy->act(obs, ActionMask::all(3), ActMode::Greedy, g);
  for (int i = 0; i < 1000; ++i)
    ASSERT_EQ(greedy->act(obs, ActionMask::all(3), ActMode::Explore, g), best);
  // Rate 0.5 over 3 actions: P(greedy action) = 0.5 + 0.5/3 = 2/3.
  auto half = makePolicy(epsilonParams(0.5, 0.5, 0.0));
  const int half_best = half->act(obs, ActionMask::all(3), ActMode::Greedy, g);
  int hits = 0;
  const int n = 30000;
  for (int i = 0; i < n; ++i)
    hits += half->act(obs, ActionMask::all(3), ActMode::Explore, g) == half_best;
  EXPECT_NEAR(hits / static_cast<double>(n), 2.0 / 3.0, 0.015);  // σ ≈ 0.0027
}

// ---------------------------------------------------------------------------
// Exploitation schedule
// ---------------------------------------------------------------------------

TEST(ExploitationSchedule, PaperValues) {
  const ExploitationSchedule s{0.0, 0.95, 0.001};
  EXPECT_DOUBLE_EQ(s.at(0), 0.0);
  EXPECT_NEAR(s.at(1), 0.001, 1e-15);
  EXPECT_NEAR(s.at(500), 0.5, 1e-12);
  EXPECT_NEAR(s.at(949), 0.949, 1e-12);
  EXPECT_DOUBLE_EQ(s.at(951), 0.95);
  EXPECT_DOUBLE_EQ(s.at(5000), 0.95);
  const ExploitationSchedule sparse{0.2, 0.95, 0.0005};  // paper Table 4
  EXPECT_NEAR(sparse.at(1000), 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(sparse.at(1500), 0.95);
}

TEST(DoubleBpQLearn, ExploitationRateGrowsWithLearnCalls) {
  auto policy = makePolicy(epsilonParams(0.2, 0.5, 0.1));
  const Batch batch = makeBatch(8, 1, true);
  Eigen::VectorXd td(8);
  const double expected[] = {0.2, 0.3, 0.4, 0.5, 0.5, 0.5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(policy->learnCalls(), i);
    EXPECT_NEAR(policy->exploitationRate(), expected[i], 1e-12) << i;
    policy->learn(batch, td);
  }
}

// ---------------------------------------------------------------------------
// learn()
// ---------------------------------------------------------------------------

TEST(DoubleBpQLearn, TargetCopiedEveryReplaceSizeCalls) {
  Params p("p");
  p.set("replace_size", 3).set("lr", 0.01);
  auto policy = makePolicy(p);
  const Batch batch = makeBatch(16, 2, false);
  Eigen::VectorXd td(16);
  const Eigen::VectorXd initial = policy->targetNetwork().parameters();
  Eigen::VectorXd copied;
  for (int call = 1; call <= 7; ++call) {
    policy->learn(batch, td);
    SCOPED_TRACE(::testing::Message() << "after call " << call);
    const auto& eval = policy->evalNetwork().parameters();
    const auto& target = policy->targetNetwork().parameters();
    EXPECT_NE(eval, initial);  // every call changes the eval net
    if (call % 3 == 0) {
      EXPECT_EQ(target, eval);  // exact copy
      copied = target;
    } else {
      EXPECT_NE(target, eval);
      EXPECT_EQ(target, call < 3 ? initial : copied);  // untouched between copies
    }
  }
}

TEST(DoubleBpQLearn, PaperAndQplanNamesTrainIdentically) {
  // replace_size / target_update_period and epsilon / greedy_probability
  // (with increment / increment_per_learn_call) are one setting each.
  Params paper("paper");
  paper.set("replace_size", 2);
  paper.child("epsilon", true).set("start", 0.1).set("end", 0.7).set("increment", 0.05);
  Params qplan("qplan");
  qplan.set("target_update_period", 2);
  qplan.child("greedy_probability", true)
      .set("start", 0.1)
      .set("end", 0.7)
      .set("increment_per_learn_call", 0.05);
  auto a = makePolicy(paper);
  auto b = makePolicy(qplan);
  const Batch batch = makeBatch(16, 2, false);
  Eigen::VectorXd td_a(16), td_b(16);
  for (int call = 1; call <= 5; ++call) {
    a->learn(batch, td_a);
    b->learn(batch, td_b);
    EXPECT_EQ(a->targetNetwork().parameters(), b->targetNetwork().parameters()) << call;
    EXPECT_EQ(a->exploitationRate(), b->exploitationRate()) << call;
  }
  EXPECT_DOUBLE_EQ(a->exploitationRate(), 0.35);
  EXPECT_NO_THROW(paper.rejectUnusedKeys("double_bp_q"));
  EXPECT_EQ(paper.getInt("target_update_period"), 2);
}

TEST(DoubleBpQLearn, TdErrorsAndLossMatchHandComputation) {
  Params p("p");
  p.set("gamma", 0.9);
  auto policy = makePolicy(p);
  Batch batch = makeBatch(6, 3, false);
  batch.weights << 2.0, 0.0, 1.0, 1.0, 0.5, 1.0;
  // y = r (terminal) or r + γ·Q_target(s', argmax_allowed Q_eval(s')).
  Eigen::VectorXd expected_td(6);
  double expected_loss = 0.0;
  for (int i = 0; i < 6; ++i) {
    const Eigen::VectorXd q = policy->qValues(batch.observations.col(i));
    double y = batch.rewards(i);
    if (batch.terminated(i) == 0.0) {
      const Eigen::VectorXd qe = forwardOne(policy->evalNetwork(), batch.next_observations.col(i));
      const Eigen::VectorXd qt =
          forwardOne(policy->targetNetwork(), batch.next_observations.col(i));
      const int a = maskedArgmax(qe, batch.next_masks[static_cast<std::size_t>(i)]);
      y += 0.9 * qt(a);
    }
    expected_td(i) = y - q(batch.actions(i));
    expected_loss += batch.weights(i) * expected_td(i) * expected_td(i) / 6.0;
  }
  Eigen::VectorXd td(6);
  const LearnResult r = policy->learn(batch, td);
  EXPECT_TRUE(td.isApprox(expected_td, 1e-12)) << td.transpose() << "\n" << expected_td.transpose();
  EXPECT_NEAR(r.loss, expected_loss, 1e-12);
  EXPECT_EQ(policy->learnCalls(), 1);
}

TEST(DoubleBpQLearn, SgdStepMovesQTowardTheTarget) {
  Params p("p");
  p.set("optimizer", "sgd").set("lr", 0.01);
  auto policy = makePolicy(p);
  const Batch batch = makeBatch(1, 4, true);
  const int a = batch.actions(0);
  Eigen::VectorXd td(1);
  const double before = policy->qValues(batch.observations.col(0))(a);
  policy->learn(batch, td);
  const double after = policy->qValues(batch.observations.col(0))(a);
  const double y = batch.rewards(0);
  EXPECT_LT(std::fabs(y - after), std::fabs(y - before));
  EXPECT_GT((after - before) * (y - before), 0.0);  // moved in the right direction
}

TEST(DoubleBpQLearn, ZeroWeightSamplesDoNotLearn) {
  auto policy = makePolicy();
  Batch batch = makeBatch(4, 5, true);
  batch.weights.setZero();
  const Eigen::VectorXd before = policy->evalNetwork().parameters();
  Eigen::VectorXd td(4);
  const LearnResult r = policy->learn(batch, td);
  EXPECT_DOUBLE_EQ(r.loss, 0.0);
  EXPECT_EQ(policy->evalNetwork().parameters(), before);
  EXPECT_GT(td.cwiseAbs().maxCoeff(), 0.0);  // TD errors are still reported
}

TEST(DoubleBpQLearn, RepeatedCallsReduceTheLossOnAFixedBatch) {
  Params p("p");
  p.set("lr", 0.01);
  auto policy = makePolicy(p);
  const Batch batch = makeBatch(64, 6, true);
  Eigen::VectorXd td(64);
  const double first = policy->learn(batch, td).loss;
  double last = first;
  for (int i = 0; i < 500; ++i) last = policy->learn(batch, td).loss;
  EXPECT_GT(first, 0.05);
  EXPECT_LT(last, 0.1 * first) << "first " << first << " last " << last;
}

TEST(AllocationCounter, SeesNewAndEigenAllocations) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  // The counter itself must work, or the next test proves nothing.
  qplan::test::AllocationScope scope;
  auto* v = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete v;
  EXPECT_GE(scope.count(), 3u);
}

// Allocations during 10 learn() calls on a warmed-up batch size, and during
// one call on a smaller batch afterwards (which needs nothing new either).
void expectLearnDoesNotAllocate(bool dueling) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  for (const char* activation : {"tanh", "relu", "sigmoid", "leaky_relu"}) {
    for (const char* optimizer : {"adam", "sgd", "rmsprop"}) {
      SCOPED_TRACE(::testing::Message() << activation << " " << optimizer);
      Params p("p");
      p.set("activation", activation).set("optimizer", optimizer).set("replace_size", 3);
      p.set("dueling", dueling).set("grad_clip_norm", 1.0);
      auto policy = makePolicy(p);
      const Batch batch = makeBatch(256, 7, false);
      Eigen::VectorXd td(256);
      policy->learn(batch, td);  // warm-up: sizes the workspaces
      std::size_t allocations = 0;
      {
        qplan::test::AllocationScope scope;
        for (int i = 0; i < 10; ++i) policy->learn(batch, td);  // includes target copies
        allocations = scope.count();
      }
      EXPECT_EQ(allocations, 0u) << "in 10 calls with batch 256";
      const Batch small = makeBatch(32, 8, false);
      {
        qplan::test::AllocationScope scope;
        policy->learn(small, td.head(32));
        allocations = scope.count();
      }
      EXPECT_EQ(allocations, 0u) << "in one call with batch 32";
    }
  }
}

TEST(DoubleBpQLearn, NoHeapAllocationAfterWarmUp) {
  expectLearnDoesNotAllocate(false);
}

TEST(DoubleBpQDueling, NoHeapAllocationAfterWarmUp) {
  expectLearnDoesNotAllocate(true);
}

TEST(DoubleBpQAct, GreedyActDoesNotAllocate) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  auto policy = makePolicy();
  const Eigen::VectorXd obs = vec({0.3, 0.1, 0.9, 0.5, 0.5});
  Rng rng(1);
  policy->act(obs, ActionMask::all(3), ActMode::Greedy, rng);
  std::size_t allocations = 0;
  {
    qplan::test::AllocationScope scope;
    for (int i = 0; i < 10; ++i) {
      policy->act(obs, ActionMask::all(3), ActMode::Greedy, rng);
      policy->act(obs, ActionMask::all(3), ActMode::Explore, rng);
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

// ---------------------------------------------------------------------------
// Dueling head (not in the paper): Q = V + A − mean(A)
// ---------------------------------------------------------------------------

// Q values from raw network outputs, written out independently of the plugin.
Eigen::VectorXd qFromRaw(const Eigen::VectorXd& raw, bool dueling) {
  if (!dueling) return raw;
  const Eigen::VectorXd adv = raw.head(3);
  return (raw(3) - adv.mean()) + adv.array();
}

TEST(DoubleBpQDueling, QValuesAreValuePlusCentredAdvantage) {
  Params p("p");
  p.set("dueling", true);
  auto policy = makePolicy(p);
  EXPECT_EQ(policy->evalNetwork().sizes(), (std::vector<int>{5, 13, 4}));
  const Eigen::VectorXd obs = vec({0.9, 0.1, 0.4, 0.2, 0.7});
  const Eigen::VectorXd raw = forwardOne(policy->evalNetwork(), obs);
  // By hand: raw = (A1, A2, A3, V); Q_a = V + A_a − (A1 + A2 + A3)/3.
  const double mean = (raw(0) + raw(1) + raw(2)) / 3.0;
  const Eigen::VectorXd q = policy->qValues(obs);
  ASSERT_EQ(q.size(), 3);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(q(a), raw(3) + raw(a) - mean, 1e-12);
  // The mean of the Q values is V.
  EXPECT_NEAR(q.mean(), raw(3), 1e-12);
  Rng rng(1);
  EXPECT_EQ(policy->act(obs, ActionMask::all(3), ActMode::Greedy, rng),
            maskedArgmax(q, ActionMask::all(3)));
}

// With SGD, one learning call moves the parameters by −lr·∇L, so the gradient
// the learner used can be read back and compared with central finite
// differences of the loss L(θ) = (1/n)·Σ w_i (y_i − Q_θ(s_i, a_i))², the
// targets y held fixed (semi-gradient, as in DQN).
class DoubleBpQGradient : public ::testing::TestWithParam<bool> {};

TEST_P(DoubleBpQGradient, LearnStepIsMinusLrTimesTheLossGradient) {
  const bool dueling = GetParam();
  const double lr = 1e-3, gamma = 0.9;
  Params p("p");
  p.set("dueling", dueling).set("optimizer", "sgd").set("lr", lr).set("gamma", gamma);
  auto policy = makePolicy(p, 21);
  Batch batch = makeBatch(7, 22, false);
  batch.weights << 1.0, 0.5, 2.0, 1.0, 0.0, 1.5, 1.0;
  const Mlp net = policy->evalNetwork();
  const Mlp target = policy->targetNetwork();
  auto q = [&](const Mlp& m, const Eigen::VectorXd& x) {
    return qFromRaw(forwardOne(m, x), dueling);
  };
  Eigen::VectorXd y(7);
  for (int i = 0; i < 7; ++i) {
    y(i) = batch.rewards(i);
    if (batch.terminated(i) == 0.0) {
      const int a = maskedArgmax(q(net, batch.next_observations.col(i)),
                                 batch.next_masks[static_cast<std::size_t>(i)]);
      y(i) += gamma * q(target, batch.next_observations.col(i))(a);
    }
  }
  auto loss = [&](const Mlp& m) {
    double l = 0.0;
    for (int i = 0; i < 7; ++i) {
      const double d = y(i) - q(m, batch.observations.col(i))(batch.actions(i));
      l += batch.weights(i) * d * d;
    }
    return l / 7.0;
  };
  Eigen::VectorXd td(7);
  const LearnResult r = policy->learn(batch, td);
  EXPECT_NEAR(r.loss, loss(net), 1e-12);
  const Eigen::VectorXd used = (net.parameters() - policy->evalNetwork().parameters()) / lr;
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < used.size(); ++k) {
    Mlp plus = net, minus = net;
    plus.parameters()(k) += h;
    minus.parameters()(k) -= h;
    const double numeric = (loss(plus) - loss(minus)) / (2 * h);
    EXPECT_NEAR(used(k), numeric, 1e-6 * std::max(1.0, std::fabs(numeric))) << "parameter " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Heads, DoubleBpQGradient, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return std::string(p.param ? "dueling" : "plain");
                         });

// ---------------------------------------------------------------------------
// save / load / transferFrom
// ---------------------------------------------------------------------------

class DoubleBpQFiles : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& f : files_) std::remove(f.c_str());
  }
  std::string path(const std::string& name) {
    files_.push_back(tempPath(name));
    return files_.back();
  }
  // A policy trained a little, so that eval and target differ.
  std::unique_ptr<DoubleBpQ> trained(Params p = Params("p"), std::uint64_t seed = 11) {
    p.set("replace_size", 3);
    auto policy = makePolicy(p, seed);
    const Batch batch = makeBatch(16, seed, false);
    Eigen::VectorXd td(16);
    for (int i = 0; i < 5; ++i) policy->learn(batch, td);
    EXPECT_NE(policy->evalNetwork().parameters(), policy->targetNetwork().parameters());
    return policy;
  }
  void expectLoadError(const std::string& file, const std::string& what, Params p = Params("p")) {
    auto policy = makePolicy(p, 99);
    try {
      policy->load(file);
      ADD_FAILURE() << "no FileFormatError, expected " << what;
    } catch (const FileFormatError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  }
  std::vector<std::string> files_;
};

TEST_F(DoubleBpQFiles, SaveLoadRoundTripGivesIdenticalQValues) {
  auto a = trained();
  const std::string file = path("roundtrip.qw");
  a->save(file);
  auto b = makePolicy(Params("p"), 12345);
  EXPECT_NE(b->evalNetwork().parameters(), a->evalNetwork().parameters());
  b->load(file);
  EXPECT_EQ(b->evalNetwork().parameters(), a->evalNetwork().parameters());
  EXPECT_EQ(b->targetNetwork().parameters(), a->targetNetwork().parameters());
  Rng rng(8);
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd obs(5);
    for (int k = 0; k < 5; ++k) obs(k) = rng.uniform01();
    EXPECT_EQ(b->qValues(obs), a->qValues(obs));  // bit for bit
  }
  // The file is a qplan weights file with the policy's metadata.
  const WeightsFile wf = readWeightsFile(file);
  EXPECT_EQ(wf.metadata.at("plugin"), "double_bp_q");
  EXPECT_EQ(wf.metadata.at("layers"), "5,13,3");
  EXPECT_EQ(wf.metadata.at("activation"), "tanh");
  EXPECT_EQ(wf.metadata.at("learn_calls"), "5");
  EXPECT_EQ(wf.values.size(), 240u);
}

TEST_F(DoubleBpQFiles, CorruptFilesThrowFileFormatErrorNamingThePath) {
  auto a = trained();
  const std::string good = path("good.qw");
  a->save(good);
  const std::string bytes = readBytes(good);
  ASSERT_GT(bytes.size(), 100u);

  std::string flipped = bytes;
  flipped[flipped.size() - 16] ^= 0x01;  // inside the last parameter value
  const std::string flipped_file = path("flipped.qw");
  writeBytes(flipped_file, flipped);
  expectLoadError(flipped_file, "checksum");

  const std::string truncated_file = path("truncated.qw");
  writeBytes(truncated_file, bytes.substr(0, bytes.size() - 20));
  expectLoadError(truncated_file, "truncated");

  const std::string tiny_file = path("tiny.qw");
  writeBytes(tiny_file, bytes.substr(0, 10));
  expectLoadError(tiny_file, "QPLANWT1");

  std::string magic = bytes;
  magic[0] = 'X';
  const std::string magic_file = path("magic.qw");
  writeBytes(magic_file, magic);
  expectLoadError(magic_file, "QPLANWT1");

  std::string version = bytes;
  version[8] = 2;  // u32 format version, little endian, right after the magic
  const std::string version_file = path("version.qw");
  writeBytes(version_file, version);
  expectLoadError(version_file, "version 2");

  const std::string appended_file = path("appended.qw");
  writeBytes(appended_file, bytes + std::string(8, '\0'));
  expectLoadError(appended_file, "oversized");

  expectLoadError(path("missing.qw"), "cannot open");
}

TEST_F(DoubleBpQFiles, WrongArchitectureOrPluginIsRejected) {
  Params small("p");
  small.set("hidden", std::vector<std::int64_t>{8});
  auto a = trained(small);
  const std::string file = path("hidden8.qw");
  a->save(file);
  expectLoadError(file, "layers=5,8,3");  // into the default hidden [13]
  try {
    makePolicy()->load(file);
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("5,13,3"), std::string::npos) << e.what();
  }
  Params relu("p");
  relu.set("hidden", std::vector<std::int64_t>{8}).set("activation", "relu");
  expectLoadError(file, "activation", relu);

  const std::string other = path("other.qw");
  WeightsFile wf;
  wf.metadata = {{"plugin", "tabular_double_q"}};
  wf.values = {1.0, 2.0};
  writeWeightsFile(other, wf);
  expectLoadError(other, "plugin=tabular_double_q");

  // Right metadata (taken from a file this policy wrote), wrong value count.
  const std::string good = path("good13.qw");
  trained()->save(good);
  WeightsFile same = readWeightsFile(good);
  same.values.assign(10, 0.5);
  const std::string short_file = path("short.qw");
  writeWeightsFile(short_file, same);
  expectLoadError(short_file, "expected 240 parameters, found 10");
}

TEST_F(DoubleBpQFiles, DuelingAndPlainFilesDoNotMix) {
  Params dueling("p");
  dueling.set("dueling", true);
  auto a = trained(dueling);
  const std::string file = path("dueling.qw");
  a->save(file);
  expectLoadError(file, "layers=5,13,4");  // the dueling head has one more output
  Params again("p");
  again.set("dueling", true);
  auto b = makePolicy(again, 5);
  b->load(file);
  EXPECT_EQ(b->qValues(vec({0.1, 0.2, 0.3, 0.4, 0.5})), a->qValues(vec({0.1, 0.2, 0.3, 0.4, 0.5})));
}

TEST_F(DoubleBpQFiles, TransferFromResetsLearnCallsAndCopiesEvalToTarget) {
  auto a = trained();
  const std::string file = path("transfer.qw");
  a->save(file);
  auto b = makePolicy(epsilonParams(0.2, 0.9, 0.1), 3);
  const Batch batch = makeBatch(8, 9, true);
  Eigen::VectorXd td(8);
  b->learn(batch, td);
  b->learn(batch, td);
  ASSERT_EQ(b->learnCalls(), 2);
  ASSERT_NEAR(b->exploitationRate(), 0.4, 1e-12);
  b->transferFrom(file);
  EXPECT_EQ(b->learnCalls(), 0);
  EXPECT_NEAR(b->exploitationRate(), 0.2, 1e-12);
  EXPECT_EQ(b->evalNetwork().parameters(), a->evalNetwork().parameters());
  // The new stage starts its target from the parent's eval weights.
  EXPECT_EQ(b->targetNetwork().parameters(), a->evalNetwork().parameters());
  // The schedule restarts: one call later the rate is start + increment.
  b->learn(batch, td);
  EXPECT_EQ(b->learnCalls(), 1);
  EXPECT_NEAR(b->exploitationRate(), 0.3, 1e-12);
}

// docs/paper-mapping.md §11: with transfer_l2 = λ, SGD adds 2λ(θ − θ_parent) to the gradient,
// so a zero-weight batch (no TD gradient) still pulls θ toward the parent.
TEST_F(DoubleBpQFiles, TransferL2PullsTowardTheParentWeights) {
  auto parent = trained();
  const std::string file = path("parent.qw");
  parent->save(file);
  const Eigen::VectorXd anchor = parent->evalNetwork().parameters();
  Params p("p");
  p.set("optimizer", "sgd").set("lr", 0.1).set("transfer_l2", 0.5);
  auto child = makePolicy(p, 3);
  child->transferFrom(file);
  Batch batch = makeBatch(8, 9, true);
  Eigen::VectorXd td(8);
  child->learn(batch, td);  // a real step moves θ away from the anchor
  const Eigen::VectorXd moved = child->evalNetwork().parameters();
  ASSERT_GT((moved - anchor).norm(), 0.0);
  batch.weights.setZero();
  child->learn(batch, td);
  // θ' = θ − lr · 2λ (θ − anchor) = θ − 0.1 (θ − anchor).
  const Eigen::VectorXd expected = moved - 0.1 * (moved - anchor);
  EXPECT_LT((child->evalNetwork().parameters() - expected).norm(), 1e-12);

  Params off("p");
  off.set("optimizer", "sgd").set("lr", 0.1);  // λ = 0: plain initialisation
  auto plain = makePolicy(off, 3);
  plain->transferFrom(file);
  plain->learn(batch, td);
  EXPECT_EQ(plain->evalNetwork().parameters(), anchor);
}

}  // namespace
}  // namespace qplan::plugins
