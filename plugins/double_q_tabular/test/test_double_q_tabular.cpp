// The tabular Double Q baseline (docs/paper-mapping.md §7): discretisation, the van Hasselt
// update for both tables, masks, the exploitation schedule, the weights file
// round trip and its failure modes, determinism, allocation-free learn()/act(),
// and learning a small grid world.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "double_q_tabular.hpp"
#include "qplan/errors.hpp"
#include "qplan/normalize.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {
namespace {

using Table = DoubleQTabular::Table;

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

/// sector3's raw feature box (range 3, D_max 30).
BoxSpace sectorSpace() {
  BoxSpace box;
  box.low = Eigen::VectorXd::Zero(5);
  box.low(4) = -M_PI;
  box.high.resize(5);
  box.high << 3, 3, 3, 30, M_PI;
  box.names = {"d_left", "d_front", "d_right", "goal_distance", "goal_bearing"};
  return box;
}

PolicyContext context(std::uint64_t seed = 1, int dim = 5, int actions = 3) {
  PolicyContext c;
  if (dim == 5) {
    c.observation_space = sectorSpace();
  } else {
    c.observation_space.low = Eigen::VectorXd::Zero(dim);
    c.observation_space.high = Eigen::VectorXd::Ones(dim);
  }
  c.action_space.n = actions;
  c.seed = seed;
  return c;
}

std::unique_ptr<DoubleQTabular> makePolicy(Params p, const PolicyContext& c) {
  auto policy = std::make_unique<DoubleQTabular>();
  policy->configure(p, c);
  return policy;
}
std::unique_ptr<DoubleQTabular> makePolicy(Params p = Params("policy"), std::uint64_t seed = 1) {
  return makePolicy(std::move(p), context(seed));
}

Params epsilonParams(double start, double end, double increment) {
  Params p("policy");
  p.child("epsilon", true).set("start", start).set("end", end).set("increment", increment);
  return p;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

/// The normalised observation the environment would hand over for raw sector3 values.
Eigen::VectorXd sectorObservation(double d1, double d2, double d3, double goal_distance,
                                  double bearing) {
  Eigen::VectorXd out(5);
  normalizeInto(vec({d1, d2, d3, goal_distance, bearing}), sectorSpace(), out);
  return out;
}

/// A random batch of normalised observations (5 dims, 3 actions).
Batch randomBatch(Rng& rng, int n, bool weighted) {
  Batch b;
  b.resize(5, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 5; ++k) {
      b.observations(k, i) = rng.uniform01();
      b.next_observations(k, i) = rng.uniform01();
    }
    b.actions(i) = static_cast<int>(rng.uniformIndex(3));
    b.rewards(i) = rng.normal();
    b.terminated(i) = rng.bernoulli(0.2) ? 1.0 : 0.0;
    b.next_masks[static_cast<std::size_t>(i)] =
        ActionMask::fromBits(3, static_cast<std::uint64_t>(rng.uniformInt(1, 7)));
    b.weights(i) = weighted ? 0.1 + 0.9 * rng.uniform01() : 1.0;
    b.indices[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i);
  }
  return b;
}

std::vector<double> table(const DoubleQTabular& p, Table t) {
  std::vector<double> out;
  for (std::int64_t s = 0; s < p.stateCount(); ++s)
    for (int a = 0; a < p.actionCount(); ++a) out.push_back(p.q(t, s, a));
  return out;
}

bool bitEqual(const std::vector<double>& x, const std::vector<double>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "qplan_test_double_q_tabular_" + std::to_string(getpid()) + "_" +
         name;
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
// Discretisation
// ---------------------------------------------------------------------------

TEST(DoubleQTabularBins, BinOfEqualBinsWithClipping) {
  EXPECT_EQ(DoubleQTabular::binOf(0.0, 4), 0);
  EXPECT_EQ(DoubleQTabular::binOf(0.2499, 4), 0);
  EXPECT_EQ(DoubleQTabular::binOf(0.25, 4), 1);
  EXPECT_EQ(DoubleQTabular::binOf(0.5, 4), 2);
  EXPECT_EQ(DoubleQTabular::binOf(0.7499, 4), 2);
  EXPECT_EQ(DoubleQTabular::binOf(0.75, 4), 3);
  EXPECT_EQ(DoubleQTabular::binOf(0.9999, 4), 3);
  // x = 1 belongs to the last bin, not to a bin `bins` past the end.
  EXPECT_EQ(DoubleQTabular::binOf(1.0, 4), 3);
  EXPECT_EQ(DoubleQTabular::binOf(1.0, 9), 8);
  EXPECT_EQ(DoubleQTabular::binOf(1.0, 1), 0);
  // Out of [0, 1] (should not happen after eq. 4, but never out of the table).
  EXPECT_EQ(DoubleQTabular::binOf(1.7, 4), 3);
  EXPECT_EQ(DoubleQTabular::binOf(-0.3, 4), 0);
  EXPECT_EQ(DoubleQTabular::binOf(std::numeric_limits<double>::quiet_NaN(), 4), 0);
  EXPECT_EQ(DoubleQTabular::binOf(std::numeric_limits<double>::infinity(), 4), 3);
  EXPECT_EQ(DoubleQTabular::binOf(0.5, 1), 0);
}

TEST(DoubleQTabularBins, FourBinsMapSectorReadingsExactly) {
  // d ∈ {0, 1, 2, 3} normalises to 0, 1/3, 2/3, 1: four bins give back d.
  for (int d = 0; d < 4; ++d) {
    const Eigen::VectorXd o = sectorObservation(d, d, d, 10, 0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(DoubleQTabular::binOf(o(k), 4), d) << "d=" << d;
  }
  // The same for every integer range: n levels i/(n−1) in n bins give i.
  for (int n = 2; n <= 12; ++n)
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(DoubleQTabular::binOf(static_cast<double>(i) / (n - 1), n), i) << n << " " << i;
}

TEST(DoubleQTabularBins, StateIndexIsMixedRadixOverDefaultBins) {
  auto policy = makePolicy();
  ASSERT_EQ(policy->bins(), (std::vector<int>{4, 4, 4, 8, 9}));
  EXPECT_EQ(policy->stateCount(), 4 * 4 * 4 * 8 * 9);
  auto index = [](int d1, int d2, int d3, int bd, int bt) {
    return (((d1 * 4 + d2) * 4 + d3) * 8 + bd) * 9 + bt;
  };
  EXPECT_EQ(policy->stateIndex(sectorObservation(0, 0, 0, 0, -M_PI)), 0);
  EXPECT_EQ(policy->stateIndex(sectorObservation(3, 3, 3, 30, M_PI)), policy->stateCount() - 1);
  // Goal distance 10 of 30 -> 8·1/3 = 2.67 -> bin 2; bearing 0 -> 9·0.5 = 4.5 -> bin 4,
  // the centre bin, which is [−20°, 20°].
  EXPECT_EQ(policy->stateIndex(sectorObservation(1, 0, 2, 10, 0)), index(1, 0, 2, 2, 4));
  EXPECT_EQ(policy->stateIndex(sectorObservation(1, 0, 2, 10, 19.9 * M_PI / 180)),
            index(1, 0, 2, 2, 4));
  EXPECT_EQ(policy->stateIndex(sectorObservation(1, 0, 2, 10, -19.9 * M_PI / 180)),
            index(1, 0, 2, 2, 4));
  EXPECT_EQ(policy->stateIndex(sectorObservation(1, 0, 2, 10, 20.1 * M_PI / 180)),
            index(1, 0, 2, 2, 5));
  EXPECT_EQ(policy->stateIndex(sectorObservation(1, 0, 2, 10, -20.1 * M_PI / 180)),
            index(1, 0, 2, 2, 3));
  // A goal farther than D_max is clipped by eq. 4 into the last distance bin.
  EXPECT_EQ(policy->stateIndex(sectorObservation(2, 3, 0, 45, -M_PI)), index(2, 3, 0, 7, 0));
  EXPECT_EQ(policy->stateIndex(sectorObservation(2, 3, 0, 30, -M_PI)), index(2, 3, 0, 7, 0));
  EXPECT_EQ(policy->stateIndex(sectorObservation(2, 3, 0, 29.9, -M_PI)), index(2, 3, 0, 7, 0));
  EXPECT_EQ(policy->stateIndex(sectorObservation(2, 3, 0, 26.2, -M_PI)), index(2, 3, 0, 6, 0));
  // Every state is hit exactly once by the bin centres.
  std::set<std::int64_t> seen;
  Eigen::VectorXd o(5);
  const auto& bins = policy->bins();
  for (int i0 = 0; i0 < bins[0]; ++i0)
    for (int i1 = 0; i1 < bins[1]; ++i1)
      for (int i2 = 0; i2 < bins[2]; ++i2)
        for (int i3 = 0; i3 < bins[3]; ++i3)
          for (int i4 = 0; i4 < bins[4]; ++i4) {
            const int idx[5] = {i0, i1, i2, i3, i4};
            for (int k = 0; k < 5; ++k) o(k) = (idx[k] + 0.5) / bins[static_cast<std::size_t>(k)];
            const std::int64_t s = policy->stateIndex(o);
            ASSERT_EQ(s, index(i0, i1, i2, i3, i4));
            seen.insert(s);
          }
  EXPECT_EQ(static_cast<std::int64_t>(seen.size()), policy->stateCount());
}

TEST(DoubleQTabularBins, CustomBinsAndWrongObservationSize) {
  Params p("p");
  p.set("bins", std::vector<std::int64_t>{2, 1, 3});
  auto policy = makePolicy(p, context(1, 3));
  EXPECT_EQ(policy->stateCount(), 6);
  // Dimension 1 has one bin: it does not matter.
  EXPECT_EQ(policy->stateIndex(vec({0.9, 0.0, 0.5})), (1 * 1 + 0) * 3 + 1);
  EXPECT_EQ(policy->stateIndex(vec({0.9, 1.0, 0.5})), (1 * 1 + 0) * 3 + 1);
  EXPECT_EQ(policy->stateIndex(vec({0.1, 0.3, 1.0})), 2);
  EXPECT_THROW(policy->stateIndex(vec({0.1, 0.2})), std::invalid_argument);
  Rng rng(1);
  EXPECT_THROW(policy->act(vec({0.1, 0.2}), ActionMask::all(3), ActMode::Greedy, rng),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------
// configure
// ---------------------------------------------------------------------------

TEST(DoubleQTabularConfigure, DefaultsAreWrittenBack) {
  Params p("policy");
  auto policy = makePolicy(p);
  EXPECT_EQ(p.getIntList("bins"), (std::vector<std::int64_t>{4, 4, 4, 8, 9}));
  EXPECT_DOUBLE_EQ(p.getDouble("lr"), 0.1);
  EXPECT_DOUBLE_EQ(p.getDouble("gamma"), 0.95);
  EXPECT_DOUBLE_EQ(p.getDouble("initial_q"), 0.0);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("start"), 0.0);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("end"), 0.95);
  EXPECT_DOUBLE_EQ(p.child("greedy_probability").getDouble("increment_per_learn_call"), 0.001);
  EXPECT_FALSE(p.has("epsilon"));
  EXPECT_NO_THROW(p.rejectUnusedKeys("double_q_tabular"));
  EXPECT_EQ(policy->actionCount(), 3);
  EXPECT_EQ(policy->learnCalls(), 0);
  EXPECT_DOUBLE_EQ(policy->exploitationRate(), 0.0);
  const PolicySpecs specs = policy->specs();
  EXPECT_TRUE(specs.supports_masks);
  EXPECT_TRUE(specs.needs_weights);
  ASSERT_NE(learnerOf(*policy), nullptr);
  const LearnerSpecs learns = learnerOf(*policy)->learnerSpecs();
  EXPECT_FALSE(learns.uses_replay);
  EXPECT_TRUE(learns.uses_importance_weights);
  EXPECT_FALSE(learns.random_initialisation);
  EXPECT_TRUE(learns.resumable);
  std::vector<ProgressValue> progress;
  policy->progress(progress);
  ASSERT_EQ(progress.size(), 1u);
  EXPECT_EQ(progress[0].name, "exploitation_rate");
  for (Table t : {Table::A, Table::B})
    for (double v : table(*policy, t)) ASSERT_EQ(v, 0.0);
  // Other observation sizes default to 4 bins per dimension.
  Params q("policy");
  auto other = makePolicy(q, context(1, 3, 4));
  EXPECT_EQ(other->bins(), (std::vector<int>{4, 4, 4}));
  EXPECT_EQ(other->stateCount(), 64);
  EXPECT_EQ(other->actionCount(), 4);
}

TEST(DoubleQTabularConfigure, InitialQFillsBothTables) {
  Params p("p");
  p.set("initial_q", 2.5);
  auto policy = makePolicy(p);
  for (Table t : {Table::A, Table::B})
    for (double v : table(*policy, t)) ASSERT_EQ(v, 2.5);
}

std::string configErrorOf(Params p, const PolicyContext& c = context()) {
  DoubleQTabular policy;
  try {
    policy.configure(p, c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return {};
}

#define EXPECT_MESSAGE_HAS(message, part) \
  EXPECT_NE(std::string(message).find(part), std::string::npos) << (message)

TEST(DoubleQTabularConfigure, BadParamsAreRejectedNamingTheKey) {
  using List = std::vector<std::int64_t>;
  {
    const std::string msg = configErrorOf(Params("p").set("bins", List{4, 4, 4}));
    EXPECT_MESSAGE_HAS(msg, "bins");
    EXPECT_MESSAGE_HAS(msg, "5 values");
    EXPECT_MESSAGE_HAS(msg, "goal_bearing");
    EXPECT_MESSAGE_HAS(msg, "got 3");
  }
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("bins", List{4, 4, 4, 8, 8, 8})), "bins");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("bins", List{4, 4, 0, 8, 8})), "bins");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("bins", List{4, 4, -2, 8, 8})), "bins");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("bins", std::string("four"))), "bins");
  {
    // 1000^5 states: far above the limit, and above int64 if multiplied naively.
    const std::string msg =
        configErrorOf(Params("p").set("bins", List{1000, 1000, 1000, 1000, 1000}));
    EXPECT_MESSAGE_HAS(msg, "bins");
    EXPECT_MESSAGE_HAS(msg, "50000000");
  }
  // Just above the limit: 2 · 3 · 8333334 > 50M; just below is accepted.
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("bins", List{8333334}), context(1, 1)), "bins");
  EXPECT_NO_THROW(makePolicy(Params("p").set("bins", List{100, 100, 10, 1, 1})));
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("lr", -0.1)), "lr");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("lr", 0.0)), "lr");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("lr", 1.5)), "lr");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("lr", std::string("fast"))), "lr");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("gamma", -0.1)), "gamma");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("gamma", 1.5)), "gamma");
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p").set("initial_q", std::string("x"))), "initial_q");
  EXPECT_MESSAGE_HAS(configErrorOf(epsilonParams(0.5, 0.2, 0.001)), "epsilon.end");
  EXPECT_MESSAGE_HAS(configErrorOf(epsilonParams(-0.1, 0.9, 0.001)), "epsilon.start");
  EXPECT_MESSAGE_HAS(configErrorOf(epsilonParams(0.0, 0.9, -0.001)), "epsilon.increment");
  Params qplan_names("p");
  qplan_names.child("greedy_probability", true).set("increment_per_learn_call", -0.001);
  EXPECT_MESSAGE_HAS(configErrorOf(qplan_names), "greedy_probability.increment_per_learn_call");
  // No actions at all.
  EXPECT_MESSAGE_HAS(configErrorOf(Params("p"), context(1, 5, 0)), "actions");
}

// ---------------------------------------------------------------------------
// The update rule (van Hasselt 2010)
// ---------------------------------------------------------------------------

// Two dimensions with 2 bins each: state = 2·bin0 + bin1.
PolicyContext smallContext(std::uint64_t seed = 1) {
  return context(seed, 2, 3);
}
Params smallParams(double lr, double gamma) {
  Params p("p");
  p.set("bins", std::vector<std::int64_t>{2, 2}).set("lr", lr).set("gamma", gamma);
  return p;
}
const Eigen::VectorXd kS = vec({0.25, 0.25});       // state 0
const Eigen::VectorXd kSNext = vec({0.75, 0.25});   // state 2
constexpr std::int64_t kState = 0, kStateNext = 2;  // their indices

/// One hand-made transition s --action 1--> s', and the table entries it reads.
struct UpdateCase {
  double a_next[3];
  double b_next[3];
  double a_sa, b_sa;  // A(s, 1), B(s, 1) before
  double reward, weight;
  bool terminated;
  ActionMask next_mask;
  double expected_a, expected_b;  // the updated entry if A (resp. B) is chosen
  double td_a, td_b;              // the TD errors in either case
};

/// Runs the case many times; each call updates exactly one table as the formula says.
void expectUpdate(const UpdateCase& c, double lr, double gamma) {
  auto policy = makePolicy(smallParams(lr, gamma), smallContext(42));
  ASSERT_EQ(policy->stateIndex(kS), kState);
  ASSERT_EQ(policy->stateIndex(kSNext), kStateNext);
  Batch batch;
  batch.resize(2, 1);
  batch.observations.col(0) = kS;
  batch.next_observations.col(0) = kSNext;
  batch.actions(0) = 1;
  batch.rewards(0) = c.reward;
  batch.terminated(0) = c.terminated ? 1.0 : 0.0;
  batch.next_masks[0] = c.next_mask;
  batch.weights(0) = c.weight;
  Eigen::VectorXd td(1);
  int a_updates = 0, b_updates = 0;
  for (int call = 0; call < 200; ++call) {
    for (int a = 0; a < 3; ++a) {
      policy->setQ(Table::A, kStateNext, a, c.a_next[a]);
      policy->setQ(Table::B, kStateNext, a, c.b_next[a]);
    }
    policy->setQ(Table::A, kState, 1, c.a_sa);
    policy->setQ(Table::B, kState, 1, c.b_sa);
    const auto a_before = table(*policy, Table::A);
    const auto b_before = table(*policy, Table::B);
    const LearnResult r = policy->learn(batch, td);
    const auto a_after = table(*policy, Table::A);
    const auto b_after = table(*policy, Table::B);
    const bool a_changed = a_after != a_before;
    const bool b_changed = b_after != b_before;
    ASSERT_NE(a_changed, b_changed) << "exactly one table is updated per sample, call " << call;
    const std::size_t entry = static_cast<std::size_t>(kState * 3 + 1);
    if (a_changed) {
      ++a_updates;
      EXPECT_NEAR(a_after[entry], c.expected_a, 1e-12);
      EXPECT_NEAR(td(0), c.td_a, 1e-12);
      EXPECT_NEAR(r.loss, c.weight * c.td_a * c.td_a, 1e-12);
      auto expected = a_before;
      expected[entry] = a_after[entry];
      EXPECT_EQ(a_after, expected) << "only A(s, a) changes";
    } else {
      ++b_updates;
      EXPECT_NEAR(b_after[entry], c.expected_b, 1e-12);
      EXPECT_NEAR(td(0), c.td_b, 1e-12);
      EXPECT_NEAR(r.loss, c.weight * c.td_b * c.td_b, 1e-12);
      auto expected = b_before;
      expected[entry] = b_after[entry];
      EXPECT_EQ(b_after, expected) << "only B(s, a) changes";
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(policy->learnCalls(), 200);
  // A fair coin: 200 flips, both sides well represented (P(< 60) ≈ 1e-8).
  EXPECT_GT(a_updates, 60);
  EXPECT_GT(b_updates, 60);
}

TEST(DoubleQTabularLearn, HandComputedUpdateWithMask) {
  // lr 0.5, γ 0.9, weight 0.8, r 0.5; s' allows {a0, a1}.
  // A branch: argmax_{a0,a1} A(s') = (5, 1) -> a0; y = 0.5 + 0.9·B(s', a0) = 0.5 + 1.8 = 2.3;
  //   δ = 2.3 − 1.5 = 0.8; A(s, 1) = 1.5 + 0.5·0.8·0.8 = 1.82.
  // B branch: argmax_{a0,a1} B(s') = (2, 30) -> a1; y = 0.5 + 0.9·A(s', a1) = 1.4;
  //   δ = 1.4 − (−2) = 3.4; B(s, 1) = −2 + 0.5·0.8·3.4 = −0.64.
  // (Unmasked, A's argmax would be a2 with B(s', a2) = −7.)
  expectUpdate({{5, 1, 9},
                {2, 30, -7},
                1.5,
                -2.0,
                0.5,
                0.8,
                false,
                ActionMask::fromBits(3, 0b011),
                1.82,
                -0.64,
                0.8,
                3.4},
               0.5, 0.9);
}

TEST(DoubleQTabularLearn, HandComputedUpdateWithoutMask) {
  // A branch: argmax A(s') = a2 (9); y = 0.5 + 0.9·(−7) = −5.8; δ = −7.3;
  //   A(s, 1) = 1.5 + 0.5·0.8·(−7.3) = −1.42.
  // B branch: argmax B(s') = a1 (30); y = 0.5 + 0.9·1 = 1.4; δ = 3.4; B(s, 1) = −0.64.
  expectUpdate({{5, 1, 9},
                {2, 30, -7},
                1.5,
                -2.0,
                0.5,
                0.8,
                false,
                ActionMask::all(3),
                -1.42,
                -0.64,
                -7.3,
                3.4},
               0.5, 0.9);
}

TEST(DoubleQTabularLearn, ArgmaxTiesGoToTheLowestAction) {
  // A(s') = (3, 3, 1): tie a0/a1 -> a0, y = 1 + 0.5·B(s', a0) = 1 + 5 = 6 (not 1 + 10 via a1).
  //   δ = 6 − 0 = 6; A(s, 1) = 0.1·6 = 0.6.
  // B(s') = (10, 20, 0) -> a1, y = 1 + 0.5·A(s', a1) = 2.5; δ = 2.5; B(s, 1) = 0.25.
  expectUpdate(
      {{3, 3, 1}, {10, 20, 0}, 0.0, 0.0, 1.0, 1.0, false, ActionMask::all(3), 0.6, 0.25, 6.0, 2.5},
      0.1, 0.5);
}

TEST(DoubleQTabularLearn, TerminalAndDeadEndDoNotBootstrap) {
  // y = r = 0.5 in both branches: δ_A = 0.5 − 1.5 = −1, δ_B = 0.5 + 2 = 2.5.
  // lr 0.5, weight 0.8: A(s, 1) = 1.5 − 0.4 = 1.1, B(s, 1) = −2 + 1 = −1.
  expectUpdate(
      {{5, 1, 9}, {2, 30, -7}, 1.5, -2.0, 0.5, 0.8, true, ActionMask::all(3), 1.1, -1.0, -1.0, 2.5},
      0.5, 0.9);
  // Not terminal, but no action is allowed in s': treated as terminal.
  expectUpdate({{5, 1, 9},
                {2, 30, -7},
                1.5,
                -2.0,
                0.5,
                0.8,
                false,
                ActionMask::fromBits(3, 0),
                1.1,
                -1.0,
                -1.0,
                2.5},
               0.5, 0.9);
}

TEST(DoubleQTabularLearn, ZeroWeightReportsTdErrorButDoesNotLearn) {
  auto policy = makePolicy(smallParams(0.5, 0.9), smallContext());
  Batch batch;
  batch.resize(2, 1);
  batch.observations.col(0) = kS;
  batch.next_observations.col(0) = kSNext;
  batch.actions(0) = 2;
  batch.rewards(0) = 3.0;
  batch.terminated(0) = 1.0;
  batch.next_masks[0] = ActionMask::all(3);
  batch.weights(0) = 0.0;
  Eigen::VectorXd td(1);
  const auto a = table(*policy, Table::A), b = table(*policy, Table::B);
  const LearnResult r = policy->learn(batch, td);
  EXPECT_EQ(td(0), 3.0);
  EXPECT_EQ(r.loss, 0.0);
  EXPECT_EQ(table(*policy, Table::A), a);
  EXPECT_EQ(table(*policy, Table::B), b);
}

TEST(DoubleQTabularLearn, BatchIsProcessedInOrder) {
  // Three identical terminal samples, r = 8, lr = 0.5, from 0: each update
  // halves the chosen table's distance to 8, and each later sample sees the
  // earlier updates. Exactly one of the 8 coin sequences must explain the
  // TD errors and the final tables.
  auto policy = makePolicy(smallParams(0.5, 0.9), smallContext(7));
  Batch batch;
  batch.resize(2, 3);
  for (int i = 0; i < 3; ++i) {
    batch.observations.col(i) = kS;
    batch.next_observations.col(i) = kSNext;
    batch.actions(i) = 0;
    batch.rewards(i) = 8.0;
    batch.terminated(i) = 1.0;
    batch.next_masks[static_cast<std::size_t>(i)] = ActionMask::all(3);
    batch.weights(i) = 1.0;
  }
  std::set<int> sequences_seen;
  for (int call = 0; call < 40; ++call) {
    policy->setQ(Table::A, kState, 0, 0.0);
    policy->setQ(Table::B, kState, 0, 0.0);
    Eigen::VectorXd td(3);
    const LearnResult r = policy->learn(batch, td);
    int matches = 0;
    for (int seq = 0; seq < 8; ++seq) {
      double qa = 0.0, qb = 0.0, loss = 0.0;
      bool ok = true;
      for (int i = 0; i < 3; ++i) {
        double& q = (seq >> i) & 1 ? qa : qb;
        const double delta = 8.0 - q;
        ok = ok && td(i) == delta;
        loss += delta * delta / 3.0;
        q += 0.5 * delta;
      }
      ok = ok && policy->q(Table::A, kState, 0) == qa && policy->q(Table::B, kState, 0) == qb &&
           std::fabs(r.loss - loss) < 1e-12;
      if (ok) {
        ++matches;
        sequences_seen.insert(seq);
      }
    }
    ASSERT_GE(matches, 1) << "no coin sequence explains call " << call << ": td " << td.transpose();
  }
  EXPECT_GT(sequences_seen.size(), 4u) << "the coin looks stuck";
}

TEST(DoubleQTabularLearn, LossIsTheWeightedMeanSquaredTdError) {
  auto policy = makePolicy();
  Rng rng(3);
  for (int n : {1, 5, 32}) {
    const Batch batch = randomBatch(rng, n, true);
    Eigen::VectorXd td = Eigen::VectorXd::Constant(n, std::nan(""));
    const LearnResult r = policy->learn(batch, td);
    double expected = 0.0;
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(std::isfinite(td(i)));
      expected += batch.weights(i) * td(i) * td(i);
    }
    EXPECT_NEAR(r.loss, expected / n, 1e-12);
  }
  EXPECT_EQ(policy->learnCalls(), 3);
}

// ---------------------------------------------------------------------------
// act()
// ---------------------------------------------------------------------------

TEST(DoubleQTabularAct, GreedyOnTheSumRespectsMaskAndDrawsNothing) {
  auto policy = makePolicy(smallParams(0.1, 0.9), smallContext());
  // A prefers a0, B prefers a1, A + B = (1, 4, 4.5) prefers a2.
  const double qa[3] = {5, 0, 2}, qb[3] = {-4, 4, 2.5};
  for (int a = 0; a < 3; ++a) {
    policy->setQ(Table::A, kState, a, qa[a]);
    policy->setQ(Table::B, kState, a, qb[a]);
  }
  auto greedy = [&](std::uint64_t bits) {
    Rng rng(9), untouched(9);
    const int a = policy->act(kS, ActionMask::fromBits(3, bits), ActMode::Greedy, rng);
    EXPECT_EQ(rng.nextU64(), untouched.nextU64()) << "Greedy drew from the rng";
    return a;
  };
  EXPECT_EQ(greedy(0b111), 2);
  EXPECT_EQ(greedy(0b011), 1);
  EXPECT_EQ(greedy(0b101), 2);
  EXPECT_EQ(greedy(0b001), 0);
  EXPECT_EQ(greedy(0b110), 2);
  // Ties: lowest allowed index.
  for (int a = 0; a < 3; ++a) {
    policy->setQ(Table::A, kState, a, a == 2 ? 0.0 : 1.0);
    policy->setQ(Table::B, kState, a, a == 2 ? 0.0 : 1.0);
  }
  EXPECT_EQ(greedy(0b111), 0);
  EXPECT_EQ(greedy(0b110), 1);
  EXPECT_EQ(greedy(0b100), 2);
  // An all-zero table (fresh) -> a0.
  auto fresh = makePolicy();
  Rng rng(1);
  EXPECT_EQ(fresh->act(sectorObservation(0, 0, 0, 5, 0), ActionMask::all(3), ActMode::Greedy, rng),
            0);
  EXPECT_THROW(policy->act(kS, ActionMask::fromBits(3, 0), ActMode::Greedy, rng), std::logic_error);
  EXPECT_THROW(policy->act(kS, ActionMask::fromBits(3, 0), ActMode::Explore, rng),
               std::logic_error);
}

TEST(DoubleQTabularAct, ExploreFollowsTheExploitationRate) {
  const Eigen::VectorXd obs = sectorObservation(0, 2, 1, 12, 0.7);
  // Rate 0: uniform over the allowed actions, never a forbidden one.
  {
    auto policy = makePolicy(epsilonParams(0.0, 0.0, 0.0));
    Rng rng(2024);
    std::vector<int> counts(3, 0);
    for (int i = 0; i < 30000; ++i)
      ++counts[static_cast<std::size_t>(
          policy->act(obs, ActionMask::fromBits(3, 0b101), ActMode::Explore, rng))];
    EXPECT_EQ(counts[1], 0);
    EXPECT_NEAR(counts[0] / 30000.0, 0.5, 0.015);
    EXPECT_NEAR(counts[2] / 30000.0, 0.5, 0.015);
  }
  // Rate 1: always the greedy action (a1 here, by its table values).
  {
    auto policy = makePolicy(epsilonParams(1.0, 1.0, 0.0));
    const std::int64_t s = policy->stateIndex(obs);
    policy->setQ(Table::A, s, 1, 1.0);
    Rng rng(5);
    for (int i = 0; i < 1000; ++i)
      ASSERT_EQ(policy->act(obs, ActionMask::all(3), ActMode::Explore, rng), 1);
    // ... but still only among the allowed ones.
    for (int i = 0; i < 1000; ++i)
      ASSERT_EQ(policy->act(obs, ActionMask::fromBits(3, 0b100), ActMode::Explore, rng), 2);
  }
  // Rate 0.5 over 3 actions: P(greedy action) = 0.5 + 0.5/3 = 2/3.
  {
    auto policy = makePolicy(epsilonParams(0.5, 0.5, 0.0));
    const std::int64_t s = policy->stateIndex(obs);
    policy->setQ(Table::B, s, 2, 1.0);
    Rng rng(6);
    int hits = 0;
    const int n = 30000;
    for (int i = 0; i < n; ++i)
      hits += policy->act(obs, ActionMask::all(3), ActMode::Explore, rng) == 2;
    EXPECT_NEAR(hits / static_cast<double>(n), 2.0 / 3.0, 0.015);
  }
}

// ---------------------------------------------------------------------------
// Exploitation schedule
// ---------------------------------------------------------------------------

TEST(DoubleQTabularSchedule, GrowsPerLearnCallAndTransferRestartsIt) {
  auto policy = makePolicy(epsilonParams(0.2, 0.5, 0.1));
  Rng rng(1);
  const Batch batch = randomBatch(rng, 1, false);
  Eigen::VectorXd td(1);
  const double expected[] = {0.2, 0.3, 0.4, 0.5, 0.5, 0.5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(policy->learnCalls(), i);
    EXPECT_NEAR(policy->exploitationRate(), expected[i], 1e-12) << i;
    policy->learn(batch, td);
  }
  // One call per learn(), whatever the batch size.
  const Batch big = randomBatch(rng, 10, false);
  Eigen::VectorXd td10(10);
  policy->learn(big, td10);
  EXPECT_EQ(policy->learnCalls(), 7);

  const std::string path = tempPath("schedule.qpw");
  policy->save(path);
  auto resumed = makePolicy(epsilonParams(0.2, 0.5, 0.1));
  resumed->load(path);
  EXPECT_EQ(resumed->learnCalls(), 7);
  EXPECT_NEAR(resumed->exploitationRate(), 0.5, 1e-12);
  auto next_stage = makePolicy(epsilonParams(0.2, 0.5, 0.1));
  next_stage->transferFrom(path);
  EXPECT_EQ(next_stage->learnCalls(), 0);
  EXPECT_NEAR(next_stage->exploitationRate(), 0.2, 1e-12);
  EXPECT_EQ(table(*next_stage, Table::A), table(*policy, Table::A));
  EXPECT_EQ(table(*next_stage, Table::B), table(*policy, Table::B));
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------
// Weights file
// ---------------------------------------------------------------------------

std::unique_ptr<DoubleQTabular> trainedPolicy(std::uint64_t seed, int calls) {
  Params p("p");
  p.set("lr", 0.3);
  auto policy = makePolicy(p, seed);
  Rng rng(seed + 100);
  Eigen::VectorXd td(8);
  for (int i = 0; i < calls; ++i) policy->learn(randomBatch(rng, 8, true), td);
  return policy;
}

TEST(DoubleQTabularWeights, SaveLoadRoundTripIsBitIdentical) {
  auto trained = trainedPolicy(3, 400);
  const auto a = table(*trained, Table::A), b = table(*trained, Table::B);
  ASSERT_NE(a, b);
  const std::string path = tempPath("roundtrip.qpw");
  trained->save(path);
  const WeightsFile file = readWeightsFile(path);
  EXPECT_EQ(file.metadata.at("plugin"), "double_q_tabular");
  EXPECT_EQ(file.metadata.at("bins"), "4,4,4,8,9");
  EXPECT_EQ(file.metadata.at("actions"), "3");
  EXPECT_EQ(file.metadata.at("learn_calls"), "400");
  ASSERT_EQ(file.values.size(), a.size() + b.size());
  // A, then B.
  EXPECT_TRUE(
      bitEqual(std::vector<double>(file.values.begin(), file.values.begin() + a.size()), a));
  EXPECT_TRUE(bitEqual(std::vector<double>(file.values.begin() + a.size(), file.values.end()), b));

  auto loaded = makePolicy(Params("p"), 99);
  loaded->load(path);
  EXPECT_TRUE(bitEqual(table(*loaded, Table::A), a));
  EXPECT_TRUE(bitEqual(table(*loaded, Table::B), b));
  EXPECT_EQ(loaded->learnCalls(), 400);
  const std::string again = tempPath("roundtrip_again.qpw");
  loaded->save(again);
  EXPECT_EQ(readBytes(again), readBytes(path));
  std::remove(path.c_str());
  std::remove(again.c_str());
}

void expectLoadFails(DoubleQTabular& policy, const std::string& path,
                     std::initializer_list<const char*> parts) {
  try {
    policy.load(path);
    ADD_FAILURE() << "loaded " << path;
  } catch (const FileFormatError& e) {
    EXPECT_MESSAGE_HAS(e.what(), path);
    for (const char* part : parts) EXPECT_MESSAGE_HAS(e.what(), part);
  }
}

TEST(DoubleQTabularWeights, LoadRejectsWrongAndCorruptFiles) {
  auto policy = makePolicy();
  policy->setQ(Table::A, 17, 2, 4.25);  // must survive every failed load
  const auto a = table(*policy, Table::A), b = table(*policy, Table::B);
  const std::string good = tempPath("good.qpw");
  policy->save(good);
  const WeightsFile original = readWeightsFile(good);

  expectLoadFails(*policy, tempPath("does_not_exist.qpw"), {"cannot open"});

  auto write = [&](const std::string& name, const WeightsFile& f) {
    const std::string path = tempPath(name);
    writeWeightsFile(path, f);
    return path;
  };
  WeightsFile f = original;
  f.metadata["plugin"] = "double_bp_q";
  expectLoadFails(*policy, write("plugin.qpw", f), {"plugin=double_bp_q"});
  f = original;
  f.metadata.erase("plugin");
  f.metadata["plugin"] = "";
  expectLoadFails(*policy, write("plugin_empty.qpw", f), {"plugin"});
  f = original;
  f.values.pop_back();
  expectLoadFails(*policy, write("short.qpw", f), {"expected"});
  f = original;
  f.values.push_back(0.0);
  expectLoadFails(*policy, write("long.qpw", f), {"expected"});
  f = original;
  f.metadata["learn_calls"] = "12abc";
  expectLoadFails(*policy, write("calls.qpw", f), {"learn_calls"});
  f = original;
  f.metadata["learn_calls"] = "-3";
  expectLoadFails(*policy, write("calls_negative.qpw", f), {"learn_calls"});

  // Saved by a table of another shape.
  Params other_bins("p");
  other_bins.set("bins", std::vector<std::int64_t>{4, 4, 4, 8, 8});
  const std::string bins_path = tempPath("bins.qpw");
  makePolicy(other_bins)->save(bins_path);
  expectLoadFails(*policy, bins_path, {"bins=4,4,4,8,8", "bins=4,4,4,8,9"});
  Params four_actions_bins("p");
  four_actions_bins.set("bins", std::vector<std::int64_t>{4, 4, 4, 8, 9});
  const std::string actions_path = tempPath("actions.qpw");
  makePolicy(four_actions_bins, context(1, 5, 4))->save(actions_path);
  expectLoadFails(*policy, actions_path, {"actions=4"});

  // Byte-level damage.
  const std::string bytes = readBytes(good);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  writeBytes(tempPath("flipped.qpw"), flipped);
  expectLoadFails(*policy, tempPath("flipped.qpw"), {"checksum"});
  writeBytes(tempPath("truncated.qpw"), bytes.substr(0, bytes.size() - 20));
  expectLoadFails(*policy, tempPath("truncated.qpw"), {});
  writeBytes(tempPath("garbage.qpw"), "definitely not a table\n");
  expectLoadFails(*policy, tempPath("garbage.qpw"), {});

  EXPECT_EQ(table(*policy, Table::A), a);
  EXPECT_EQ(table(*policy, Table::B), b);
  EXPECT_EQ(policy->q(Table::A, 17, 2), 4.25);
  policy->load(good);  // and the good file still loads
  EXPECT_EQ(table(*policy, Table::A), a);
}

// ---------------------------------------------------------------------------
// Determinism and allocation
// ---------------------------------------------------------------------------

TEST(DoubleQTabularDeterminism, SameSeedSameTablesOtherSeedOtherCoins) {
  auto a = trainedPolicy(11, 300);
  auto b = trainedPolicy(11, 300);
  EXPECT_TRUE(bitEqual(table(*a, Table::A), table(*b, Table::A)));
  EXPECT_TRUE(bitEqual(table(*a, Table::B), table(*b, Table::B)));
  // Same batches, another policy seed: the coin flips, hence the tables, differ.
  Params p("p");
  p.set("lr", 0.3);
  auto c = makePolicy(p, 12);
  Rng rng(11 + 100);
  Eigen::VectorXd td(8);
  for (int i = 0; i < 300; ++i) c->learn(randomBatch(rng, 8, true), td);
  EXPECT_NE(table(*a, Table::A), table(*c, Table::A));
  // Explore with equal rng seeds chooses equally.
  Rng ra(5), rb(5);
  Rng obs_rng(6);
  auto pa = trainedPolicy(1, 50);
  auto pb = trainedPolicy(1, 50);
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd o(5);
    for (int k = 0; k < 5; ++k) o(k) = obs_rng.uniform01();
    ASSERT_EQ(pa->act(o, ActionMask::all(3), ActMode::Explore, ra),
              pb->act(o, ActionMask::all(3), ActMode::Explore, rb));
  }
}

TEST(DoubleQTabularAllocation, LearnAndActDoNotAllocateAfterConfigure) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  auto policy = makePolicy();
  Rng rng(8);
  const Batch one = randomBatch(rng, 1, true);
  const Batch many = randomBatch(rng, 64, true);
  Eigen::VectorXd td(64);
  const Eigen::VectorXd obs = sectorObservation(1, 2, 0, 7, -0.4);
  Rng act_rng(3);
  std::size_t allocations = 0;
  {
    qplan::test::AllocationScope scope;  // no warm-up call at all
    for (int i = 0; i < 20; ++i) {
      policy->learn(one, td.head(1));
      policy->learn(many, td);
      policy->act(obs, ActionMask::all(3), ActMode::Explore, act_rng);
      policy->act(obs, ActionMask::fromBits(3, 0b101), ActMode::Greedy, act_rng);
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

// ---------------------------------------------------------------------------
// Learning: a small grid world
// ---------------------------------------------------------------------------

// A 6×4 grid, goal at (4, 1). Actions: 0 left, 1 right, 2 down, 3 up; moves off
// the grid are masked out. The observation is (x/5, y/3), 6 × 4 bins; reaching
// the goal gives +10 and ends the episode, every other step costs 1. An optimal
// action is one that reduces the Manhattan distance to the goal.
struct GridToy {
  static constexpr int kW = 6, kH = 4, kGoalX = 4, kGoalY = 1;
  static constexpr int kDx[4] = {-1, 1, 0, 0};
  static constexpr int kDy[4] = {0, 0, -1, 1};
  static Eigen::VectorXd obs(int x, int y) { return vec({x / (kW - 1.0), y / (kH - 1.0)}); }
  static ActionMask mask(int x, int y) {
    ActionMask m = ActionMask::all(4);
    for (int a = 0; a < 4; ++a) {
      const int nx = x + kDx[a], ny = y + kDy[a];
      if (nx < 0 || ny < 0 || nx >= kW || ny >= kH) m.set(a, false);
    }
    return m;
  }
  static int distance(int x, int y) { return std::abs(x - kGoalX) + std::abs(y - kGoalY); }
};

TEST(DoubleQTabularLearning, LearnsTheOptimalActionInEveryStateOfAGrid) {
  Params p("p");
  p.set("bins", std::vector<std::int64_t>{GridToy::kW, GridToy::kH})
      .set("lr", 0.2)
      .set("gamma", 0.9);
  p.child("epsilon", true).set("start", 0.0).set("end", 0.8).set("increment", 2e-4);
  auto policy = makePolicy(p, context(2024, 2, 4));
  ASSERT_EQ(policy->stateCount(), GridToy::kW * GridToy::kH);

  Rng env_rng(1), act_rng(2);
  Batch batch;
  batch.resize(2, 1);
  batch.weights(0) = 1.0;
  Eigen::VectorXd td(1);
  const int kSteps = 20000;
  int steps = 0;
  while (steps < kSteps) {
    int x, y;
    do {
      x = env_rng.uniformInt(0, GridToy::kW - 1);
      y = env_rng.uniformInt(0, GridToy::kH - 1);
    } while (GridToy::distance(x, y) == 0);
    for (int t = 0; t < 40 && steps < kSteps; ++t) {
      ++steps;
      const int a = policy->act(GridToy::obs(x, y), GridToy::mask(x, y), ActMode::Explore, act_rng);
      const int nx = x + GridToy::kDx[a], ny = y + GridToy::kDy[a];
      const bool goal = GridToy::distance(nx, ny) == 0;
      batch.observations.col(0) = GridToy::obs(x, y);
      batch.actions(0) = a;
      batch.rewards(0) = goal ? 10.0 : -1.0;
      batch.next_observations.col(0) = GridToy::obs(nx, ny);
      batch.terminated(0) = goal ? 1.0 : 0.0;
      batch.next_masks[0] = GridToy::mask(nx, ny);
      policy->learn(batch, td);
      x = nx;
      y = ny;
      if (goal) break;  // a step cut by the 40-step limit is truncated: it still bootstrapped
    }
  }
  EXPECT_EQ(policy->learnCalls(), kSteps);

  Rng unused(0);
  for (int y = 0; y < GridToy::kH; ++y)
    for (int x = 0; x < GridToy::kW; ++x) {
      const int d = GridToy::distance(x, y);
      if (d == 0) continue;
      SCOPED_TRACE(::testing::Message() << "cell (" << x << ", " << y << ")");
      const int a = policy->act(GridToy::obs(x, y), GridToy::mask(x, y), ActMode::Greedy, unused);
      EXPECT_EQ(GridToy::distance(x + GridToy::kDx[a], y + GridToy::kDy[a]), d - 1)
          << "action " << a << " is not optimal";
      // Both tables estimate Q*(s, a) = −Σ_{k<d−1} γ^k + 10·γ^{d−1}.
      const double q_star =
          -(1.0 - std::pow(0.9, d - 1)) / (1.0 - 0.9) + 10.0 * std::pow(0.9, d - 1);
      const std::int64_t s = policy->stateIndex(GridToy::obs(x, y));
      EXPECT_NEAR(policy->q(Table::A, s, a), q_star, 0.05);
      EXPECT_NEAR(policy->q(Table::B, s, a), q_star, 0.05);
    }
  // Greedy rollouts from every cell reach the goal on a shortest path.
  for (int y0 = 0; y0 < GridToy::kH; ++y0)
    for (int x0 = 0; x0 < GridToy::kW; ++x0) {
      int x = x0, y = y0, steps_taken = 0;
      while (GridToy::distance(x, y) > 0 && steps_taken < 50) {
        const int a = policy->act(GridToy::obs(x, y), GridToy::mask(x, y), ActMode::Greedy, unused);
        x += GridToy::kDx[a];
        y += GridToy::kDy[a];
        ++steps_taken;
      }
      EXPECT_EQ(steps_taken, GridToy::distance(x0, y0)) << "from (" << x0 << ", " << y0 << ")";
    }
}

}  // namespace
}  // namespace qplan::plugins
