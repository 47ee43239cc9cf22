// Prioritised replay (replay_per): the SumTree, the rank order, and both
// variants of the buffer, proportional (eq. 10) and rank-based (eq. 11).
// Every random draw uses a fixed seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "prioritized_replay.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "sum_tree.hpp"

namespace qplan::plugins {
namespace {

// 0.1% critical values of the χ² distribution, P(χ²_df > c) = 0.001, for the
// degrees of freedom used below (from the regularised incomplete gamma
// function; they agree with the usual tables).
constexpr double kChi2Crit4 = 18.467;
constexpr double kChi2Crit5 = 20.515;
constexpr double kChi2Crit9 = 27.877;
constexpr double kChi2Crit19 = 43.820;
constexpr double kChi2Crit49 = 85.351;

constexpr int kDim = 2;

// A transition whose fields encode `id`, so a sample can be traced back.
Transition transition(int id) {
  Transition t;
  t.observation = Eigen::VectorXd::Constant(kDim, id);
  t.next_observation = Eigen::VectorXd::Constant(kDim, id + 0.5);
  t.action = id % 3;
  t.reward = 100.0 + id;
  t.terminated = id % 2 == 1;
  t.next_mask = ActionMask::fromBits(3, static_cast<std::uint64_t>(id % 7 + 1));
  return t;
}
int idOf(const Batch& b, int k) {
  return static_cast<int>(std::lround(b.rewards(k) - 100.0));
}

struct Config {
  std::int64_t capacity = 16;
  std::string variant = "proportional";
  double alpha = 0.6;
  double beta_start = 0.4;
  double epsilon = 1e-3;
  double clip = 0.0;
};

std::unique_ptr<PrioritizedReplay> makeReplay(const Config& c) {
  auto r = std::make_unique<PrioritizedReplay>();
  Params p("replay");
  p.set("capacity", c.capacity);
  p.set("variant", c.variant);
  p.set("alpha", c.alpha);
  p.set("beta_start", c.beta_start);
  p.set("priority_epsilon", c.epsilon);
  p.set("priority_clip", c.clip);
  r->configure(p, kDim);
  return r;
}

void fill(PrioritizedReplay& r, int first_id, int count) {
  for (int id = first_id; id < first_id + count; ++id) r.add(transition(id));
}

void update(PrioritizedReplay& r, const std::vector<std::size_t>& slots,
            const std::vector<double>& td) {
  r.updatePriorities(
      slots, Eigen::Map<const Eigen::VectorXd>(td.data(), static_cast<Eigen::Index>(td.size())));
}

std::vector<std::size_t> iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), std::size_t{0});
  return v;
}

std::vector<double> normalised(std::vector<double> v) {
  const double total = std::accumulate(v.begin(), v.end(), 0.0);
  for (double& x : v) x /= total;
  return v;
}

// P(i) of eq. 10 for the given TD errors.
std::vector<double> proportionalProbabilities(const std::vector<double>& td, double alpha,
                                              double epsilon) {
  std::vector<double> p;
  for (double d : td) p.push_back(std::pow(std::fabs(d) + epsilon, alpha));
  return normalised(p);
}

// Rank of each entry by |δ|, 1 = largest (no ties expected).
std::vector<int> ranksOf(const std::vector<double>& td) {
  std::vector<std::size_t> order = iota(td.size());
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::fabs(td[a]) > std::fabs(td[b]); });
  std::vector<int> rank(td.size());
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<int>(r) + 1;
  return rank;
}

// P(i) of eq. 11: (1/rank)^α normalised.
std::vector<double> rankProbabilities(const std::vector<int>& rank, double alpha) {
  std::vector<double> p;
  for (int r : rank) p.push_back(std::pow(static_cast<double>(r), -alpha));
  return normalised(p);
}

// Per-slot counts over `batches` calls of sample(batch), checking every
// sample on the way.
std::vector<double> sampleCounts(PrioritizedReplay& r, std::uint64_t seed, int batches, int batch) {
  Rng rng(seed);
  Batch b;
  std::vector<double> counts(r.size(), 0.0);
  for (int i = 0; i < batches; ++i) {
    r.sample(batch, rng, b);
    for (std::size_t index : b.indices) {
      EXPECT_LT(index, r.size());
      if (index < r.size()) counts[index] += 1.0;
    }
  }
  return counts;
}

// Pearson's χ² of the counts against `expected` probabilities (all > 0).
double chiSquare(const std::vector<double>& counts, const std::vector<double>& expected) {
  EXPECT_EQ(counts.size(), expected.size());
  const double n = std::accumulate(counts.begin(), counts.end(), 0.0);
  double chi = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double e = n * expected[i];
    chi += (counts[i] - e) * (counts[i] - e) / e;
  }
  return chi;
}

void report(const char* what, double chi, int df, double crit) {
  std::printf("[ chi2     ] %-58s %12.2f  (df %d, 0.1%% critical %.3f)\n", what, chi, df, crit);
}

// ============================================================================
// SumTree
// ============================================================================

TEST(SumTree, HandComputedWithNonPowerOfTwoCapacity) {
  SumTree<double> t(5);  // 8 leaves inside: 5..7 are padding
  EXPECT_EQ(t.capacity(), 5u);
  EXPECT_EQ(t.total(), 0.0);
  EXPECT_EQ(t.minimum(), std::numeric_limits<double>::infinity());
  const double leaves[] = {3.0, 0.0, 1.0, 4.0, 2.0};
  for (std::size_t i = 0; i < 5; ++i) t.set(i, leaves[i]);
  EXPECT_EQ(t.total(), 10.0);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(t.get(i), leaves[i]) << i;
  EXPECT_EQ(t.minimum(), 0.0);  // leaf 1 was set, to 0
  // Prefix sums: [0, 3) -> 0, leaf 1 is empty, [3, 4) -> 2, [4, 8) -> 3, [8, 10) -> 4.
  const std::pair<double, std::size_t> cases[] = {
      {0.0, 0}, {2.5, 0}, {2.999, 0}, {3.0, 2}, {3.5, 2},   {3.999, 2},
      {4.0, 3}, {6.0, 3}, {7.999, 3}, {8.0, 4}, {9.999, 4}, {std::nextafter(10.0, 0.0), 4}};
  for (const auto& [mass, leaf] : cases) EXPECT_EQ(t.find(mass), leaf) << "mass " << mass;
  // Sweep: never the zero leaf 1, never a padding leaf.
  for (int k = 0; k < 10000; ++k) {
    const std::size_t leaf = t.find(k * 0.001);
    EXPECT_NE(leaf, 1u) << k;
    EXPECT_LT(leaf, 5u) << k;
  }
  // Changing a leaf updates every sum above it.
  t.set(1, 5.0);
  EXPECT_EQ(t.total(), 15.0);
  EXPECT_EQ(t.minimum(), 1.0);
  EXPECT_EQ(t.find(3.0), 1u);
  EXPECT_EQ(t.find(7.999), 1u);
  EXPECT_EQ(t.find(8.0), 2u);
  EXPECT_EQ(t.find(9.0), 3u);
  EXPECT_EQ(t.find(13.0), 4u);
}

TEST(SumTree, LeadingAndTrailingZeroLeavesAreNeverReturned) {
  SumTree<double> t(6);
  const double leaves[] = {0.0, 2.0, 0.0, 0.0, 5.0, 0.0};
  for (std::size_t i = 0; i < 6; ++i) t.set(i, leaves[i]);
  EXPECT_EQ(t.total(), 7.0);
  EXPECT_EQ(t.find(0.0), 1u);  // not leaf 0, which is empty
  EXPECT_EQ(t.find(1.999), 1u);
  EXPECT_EQ(t.find(2.0), 4u);  // not the empty leaves 2 and 3
  EXPECT_EQ(t.find(6.999), 4u);
  EXPECT_EQ(t.find(std::nextafter(7.0, 0.0)), 4u);  // not leaf 5, nor padding
}

TEST(SumTree, RoundingNeverLeadsIntoAZeroLeaf) {
  // With these leaves, the mass just below the total, minus the left half's
  // sum, rounds up to exactly the last non-zero leaf's value: a search that
  // only compared against the left child would step right into leaf 3 (0).
  const double a = 0.14833683617563198, b = 0.2563161566504134, c = 5.6084931366165005;
  SumTree<double> t(4);
  t.set(0, a);
  t.set(1, b);
  t.set(2, c);
  t.set(3, 0.0);
  const double mass = std::nextafter(t.total(), 0.0);
  ASSERT_GE(mass, a + b);
  ASSERT_GE(mass - (a + b), c);  // the rounding this test is about
  EXPECT_EQ(t.find(mass), 2u);
}

TEST(SumTree, MinimumCountsOnlyLeavesThatWereSet) {
  SumTree<double> t(7);
  t.set(2, 5.0);
  EXPECT_EQ(t.minimum(), 5.0);  // the unset leaves do not count as 0
  t.set(6, 3.0);
  EXPECT_EQ(t.minimum(), 3.0);
  t.set(6, 8.0);  // raising the minimum leaf recomputes the minimum
  EXPECT_EQ(t.minimum(), 5.0);
  t.set(0, 0.5);
  EXPECT_EQ(t.minimum(), 0.5);
  EXPECT_EQ(t.total(), 13.5);
  // A type without an infinity: "no leaf set" is its largest value.
  SumTree<int> ti(3);
  EXPECT_EQ(ti.minimum(), std::numeric_limits<int>::max());
  ti.set(1, 4);
  ti.set(2, 6);
  EXPECT_EQ(ti.minimum(), 4);
  EXPECT_EQ(ti.total(), 10);
  EXPECT_EQ(ti.find(3), 1u);
  EXPECT_EQ(ti.find(4), 2u);
}

TEST(SumTree, CapacityOne) {
  SumTree<double> t(1);
  t.set(0, 2.5);
  EXPECT_EQ(t.total(), 2.5);
  EXPECT_EQ(t.minimum(), 2.5);
  EXPECT_EQ(t.find(0.0), 0u);
  EXPECT_EQ(t.find(2.4), 0u);
}

TEST(SumTree, MatchesBruteForceUnderRandomUpdates) {
  // Integer-valued leaves keep every partial sum exact, so the brute-force
  // answer is unambiguous.
  const std::size_t n = 13;
  SumTree<double> t(n);
  std::vector<double> leaf(n, 0.0);
  std::vector<bool> set(n, false);
  Rng rng(11);
  for (int step = 0; step < 2000; ++step) {
    const std::size_t i = rng.uniformIndex(n);
    leaf[i] = rng.bernoulli(0.3) ? 0.0 : static_cast<double>(rng.uniformInt(1, 9));
    set[i] = true;
    t.set(i, leaf[i]);
    const double total = std::accumulate(leaf.begin(), leaf.end(), 0.0);
    ASSERT_EQ(t.total(), total) << step;
    double minimum = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j)
      if (set[j]) minimum = std::min(minimum, leaf[j]);
    ASSERT_EQ(t.minimum(), minimum) << step;
    if (total == 0.0) continue;
    for (int q = 0; q < 5; ++q) {
      const double mass = rng.uniform01() * total;
      std::size_t expected = 0;
      double prefix = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        if (leaf[j] > 0.0 && mass < prefix + leaf[j]) {
          expected = j;
          break;
        }
        prefix += leaf[j];
      }
      ASSERT_EQ(t.find(mass), expected) << "step " << step << " mass " << mass;
    }
  }
}

TEST(SumTree, RejectsBadInput) {
  EXPECT_THROW(SumTree<double>(0), std::invalid_argument);
  SumTree<double> t(5);
  EXPECT_THROW(t.set(5, 1.0), std::out_of_range);
  EXPECT_THROW(t.set(0, -1.0), std::invalid_argument);
  EXPECT_THROW(t.set(0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(t.get(5)), std::out_of_range);
  EXPECT_EQ(t.total(), 0.0);
}

// ============================================================================
// RankOrder
// ============================================================================

TEST(RankOrder, MatchesABruteForceSortWithTies) {
  const std::size_t n = 40;
  RankOrder order;
  order.reset(n);
  // Model: priority and insertion count per present slot.
  std::vector<double> prio(n, 0.0);
  std::vector<long> stamp(n, -1);  // -1: absent
  long clock = 0;
  Rng rng(12);
  for (int step = 0; step < 3000; ++step) {
    const std::size_t s = rng.uniformIndex(n);
    if (stamp[s] >= 0 && rng.bernoulli(0.3)) {
      order.erase(s);
      stamp[s] = -1;
    } else {
      if (stamp[s] >= 0) order.erase(s);
      prio[s] = static_cast<double>(rng.uniformInt(0, 6));  // many ties
      order.insert(s, prio[s]);
      stamp[s] = clock++;
    }
    std::vector<std::size_t> present;
    for (std::size_t j = 0; j < n; ++j)
      if (stamp[j] >= 0) present.push_back(j);
    std::sort(present.begin(), present.end(), [&](std::size_t a, std::size_t b) {
      return prio[a] > prio[b] || (prio[a] == prio[b] && stamp[a] > stamp[b]);
    });
    ASSERT_EQ(order.size(), present.size()) << step;
    for (std::size_t r = 0; r < present.size(); ++r) {
      ASSERT_EQ(order.slotAt(r + 1), present[r]) << "step " << step << " rank " << r + 1;
      ASSERT_EQ(order.rankOf(present[r]), r + 1) << "step " << step;
      ASSERT_EQ(order.priority(present[r]), prio[present[r]]);
    }
  }
}

TEST(RankOrder, RejectsMisuse) {
  RankOrder order;
  order.reset(3);
  order.insert(1, 2.0);
  EXPECT_TRUE(order.contains(1));
  EXPECT_FALSE(order.contains(0));
  EXPECT_FALSE(order.contains(7));
  EXPECT_THROW(order.insert(1, 3.0), std::logic_error);
  EXPECT_THROW(order.insert(3, 3.0), std::out_of_range);
  EXPECT_THROW(order.insert(0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(order.erase(0), std::logic_error);
  EXPECT_THROW(static_cast<void>(order.rankOf(2)), std::logic_error);
  EXPECT_THROW(static_cast<void>(order.slotAt(0)), std::out_of_range);
  EXPECT_THROW(static_cast<void>(order.slotAt(2)), std::out_of_range);
  EXPECT_EQ(order.slotAt(1), 1u);
}

// ============================================================================
// Configuration
// ============================================================================

TEST(PrioritizedReplay, DefaultsWrittenBack) {
  PrioritizedReplay r;
  Params p("replay");
  r.configure(p, kDim);
  EXPECT_TRUE(r.specs().prioritised);
  EXPECT_EQ(r.variant(), PrioritizedReplay::Variant::Proportional);
  EXPECT_EQ(r.capacity(), 20000u);
  EXPECT_EQ(p.getString("variant"), "proportional");
  EXPECT_EQ(p.getInt("capacity"), 20000);
  EXPECT_DOUBLE_EQ(p.getDouble("alpha"), 0.6);
  EXPECT_DOUBLE_EQ(p.getDouble("beta_start"), 0.4);
  EXPECT_DOUBLE_EQ(p.getDouble("priority_epsilon"), 1e-3);
  EXPECT_EQ(p.getDouble("priority_clip"), 0.0);
  Params rank("replay");
  rank.set("variant", "rank");
  r.configure(rank, kDim);
  EXPECT_EQ(r.variant(), PrioritizedReplay::Variant::Rank);
}

TEST(PrioritizedReplay, BadParamsAreConfigErrorsNamingTheKey) {
  struct Bad {
    const char* key;
    std::function<void(Params&)> set;
  };
  const std::vector<Bad> bad = {
      {"variant", [](Params& p) { p.set("variant", "bogus"); }},
      {"variant", [](Params& p) { p.set("variant", 3); }},
      {"capacity", [](Params& p) { p.set("capacity", 0); }},
      {"capacity", [](Params& p) { p.set("capacity", "many"); }},
      {"alpha", [](Params& p) { p.set("alpha", -0.1); }},
      {"alpha", [](Params& p) { p.set("alpha", 10.5); }},
      {"alpha", [](Params& p) { p.set("alpha", "much"); }},
      {"beta_start", [](Params& p) { p.set("beta_start", -0.1); }},
      {"beta_start", [](Params& p) { p.set("beta_start", 1.5); }},
      {"priority_epsilon", [](Params& p) { p.set("priority_epsilon", 0.0); }},
      {"priority_epsilon", [](Params& p) { p.set("priority_epsilon", -1.0); }},
      {"priority_clip", [](Params& p) { p.set("priority_clip", -1.0); }},
      // A clip below ε would make every priority the clip.
      {"priority_clip", [](Params& p) { p.set("priority_clip", 1e-4); }},
  };
  for (const auto& b : bad) {
    for (const char* variant : {"proportional", "rank"}) {
      Params p("replay.yaml");
      p.set("variant", variant);
      b.set(p);
      PrioritizedReplay r;
      try {
        r.configure(p, kDim);
        ADD_FAILURE() << b.key << ": bad value accepted (" << variant << ")";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(b.key), std::string::npos) << e.what();
      }
    }
  }
  // The error for an unknown variant lists the choices.
  Params p("replay.yaml");
  p.set("variant", "bogus");
  PrioritizedReplay r;
  try {
    r.configure(p, kDim);
    ADD_FAILURE() << "variant bogus accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("proportional, rank"), std::string::npos) << e.what();
  }
  Params ok("replay.yaml");
  EXPECT_THROW(r.configure(ok, 0), std::invalid_argument);
}

// ============================================================================
// Sampling distribution: χ² goodness of fit, both variants
// ============================================================================

// TD errors with distinct |δ| for `n` slots, in scrambled order and with
// mixed signs, spanning 0.05 .. 9.55 so that p^α and p differ clearly.
std::vector<double> scrambledTdErrors(int n) {
  std::vector<double> td;
  for (int i = 0; i < n; ++i) {
    const double magnitude = 0.05 + 0.5 * ((7 * i) % n);
    td.push_back(i % 2 == 0 ? magnitude : -magnitude);
  }
  return td;
}

TEST(PrioritizedReplay, ProportionalSamplingMatchesEq10ChiSquare) {
  // 20 of 24 slots filled: P must be over the stored samples only.
  const Config c{24, "proportional", 0.6, 0.4, 1e-3, 0.0};
  auto r = makeReplay(c);
  fill(*r, 0, 20);
  const std::vector<double> td = scrambledTdErrors(20);
  update(*r, iota(20), td);
  const std::vector<double> expected = proportionalProbabilities(td, c.alpha, c.epsilon);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_NEAR(r->probability(i), expected[i], 1e-12) << i;
  for (std::size_t i = 20; i < 24; ++i) EXPECT_EQ(r->probability(i), 0.0);

  // 200k draws in batches of 32 (stratified), and 100k single draws (plain
  // multinomial, where χ² has its textbook distribution).
  const std::vector<double> counts = sampleCounts(*r, 101, 6250, 32);
  const double chi = chiSquare(counts, expected);
  report("proportional, batch 32, vs eq. 10", chi, 19, kChi2Crit19);
  EXPECT_LT(chi, kChi2Crit19);
  const std::vector<double> single = sampleCounts(*r, 102, 100000, 1);
  const double chi_single = chiSquare(single, expected);
  report("proportional, batch 1, vs eq. 10", chi_single, 19, kChi2Crit19);
  EXPECT_LT(chi_single, kChi2Crit19);

  // Negative controls on the same counts: the statistic does discriminate.
  const double chi_uniform = chiSquare(counts, std::vector<double>(20, 1.0 / 20));
  // "α multiplied instead of raised to": α·p normalises to p, i.e. α = 1.
  std::vector<double> times_alpha;
  for (double d : td) times_alpha.push_back(c.alpha * (std::fabs(d) + c.epsilon));
  const double chi_times_alpha = chiSquare(counts, normalised(times_alpha));
  const double chi_alpha_half = chiSquare(counts, proportionalProbabilities(td, 0.5, c.epsilon));
  report("proportional counts vs uniform (negative control)", chi_uniform, 19, kChi2Crit19);
  report("proportional counts vs alpha*p (negative control)", chi_times_alpha, 19, kChi2Crit19);
  report("proportional counts vs p^0.5 (negative control)", chi_alpha_half, 19, kChi2Crit19);
  EXPECT_GT(chi_uniform, 10 * kChi2Crit19);
  EXPECT_GT(chi_times_alpha, 10 * kChi2Crit19);
  EXPECT_GT(chi_alpha_half, kChi2Crit19);
}

TEST(PrioritizedReplay, RankSamplingMatchesEq11ChiSquare) {
  const Config c{24, "rank", 0.7, 0.4, 1e-3, 0.0};
  auto r = makeReplay(c);
  fill(*r, 0, 20);
  const std::vector<double> td = scrambledTdErrors(20);
  update(*r, iota(20), td);
  const std::vector<int> rank = ranksOf(td);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(r->rankOf(i), static_cast<std::size_t>(rank[i]));
  const std::vector<double> expected = rankProbabilities(rank, c.alpha);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_NEAR(r->probability(i), expected[i], 1e-12) << i;
  for (std::size_t i = 20; i < 24; ++i) EXPECT_EQ(r->probability(i), 0.0);

  const std::vector<double> counts = sampleCounts(*r, 201, 6250, 32);
  const double chi = chiSquare(counts, expected);
  report("rank, batch 32, vs eq. 11", chi, 19, kChi2Crit19);
  EXPECT_LT(chi, kChi2Crit19);
  const std::vector<double> single = sampleCounts(*r, 202, 100000, 1);
  const double chi_single = chiSquare(single, expected);
  report("rank, batch 1, vs eq. 11", chi_single, 19, kChi2Crit19);
  EXPECT_LT(chi_single, kChi2Crit19);

  // Negative controls.
  const double chi_uniform = chiSquare(counts, std::vector<double>(20, 1.0 / 20));
  const double chi_no_alpha = chiSquare(counts, rankProbabilities(rank, 1.0));  // α ignored
  std::vector<int> reversed;  // rank 1 = smallest |δ|
  for (int x : rank) reversed.push_back(21 - x);
  const double chi_reversed = chiSquare(counts, rankProbabilities(reversed, c.alpha));
  const double chi_proportional = chiSquare(counts, proportionalProbabilities(td, c.alpha, 1e-3));
  report("rank counts vs uniform (negative control)", chi_uniform, 19, kChi2Crit19);
  report("rank counts vs (1/rank)^1 (negative control)", chi_no_alpha, 19, kChi2Crit19);
  report("rank counts vs reversed ranks (negative control)", chi_reversed, 19, kChi2Crit19);
  report("rank counts vs proportional eq. 10 (negative control)", chi_proportional, 19,
         kChi2Crit19);
  EXPECT_GT(chi_uniform, 10 * kChi2Crit19);
  EXPECT_GT(chi_no_alpha, 10 * kChi2Crit19);
  EXPECT_GT(chi_reversed, 10 * kChi2Crit19);
  EXPECT_GT(chi_proportional, 10 * kChi2Crit19);
}

// ============================================================================
// Importance weights and β annealing
// ============================================================================

// Samples a few batches and checks each sample's weight against `w` (by slot).
void expectWeights(PrioritizedReplay& r, const std::vector<double>& w, std::uint64_t seed) {
  Rng rng(seed);
  Batch b;
  std::set<std::size_t> seen;
  for (int i = 0; i < 20; ++i) {
    r.sample(8, rng, b);
    for (int k = 0; k < b.size(); ++k) {
      const std::size_t slot = b.indices[static_cast<std::size_t>(k)];
      ASSERT_LT(slot, w.size());
      EXPECT_NEAR(b.weights(k), w[slot], 1e-12) << "slot " << slot << " beta " << r.beta();
      seen.insert(slot);
    }
  }
  EXPECT_EQ(seen.size(), w.size());
}

TEST(PrioritizedReplay, ProportionalImportanceWeightsHandComputed) {
  // 4 of 6 slots filled (N = 4). ε = 1 and δ = {3, -8, 0, 15}:
  // p = {4, 9, 1, 16}, p^0.5 = {2, 3, 1, 4}, P = {0.2, 0.3, 0.1, 0.4}.
  // w_i = (4·P_i)^-β / (4·0.1)^-β = (P_i/0.1)^-β.
  auto r = makeReplay({6, "proportional", 0.5, 0.4, 1.0, 0.0});
  fill(*r, 0, 4);
  update(*r, iota(4), {3.0, -8.0, 0.0, 15.0});
  const double p[] = {0.2, 0.3, 0.1, 0.4};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r->probability(i), p[i], 1e-15);
  EXPECT_DOUBLE_EQ(r->beta(), 0.4);
  // β = 0.4: {2^-0.4, 3^-0.4, 1, 4^-0.4}
  expectWeights(*r, {0.757858283255199, 0.6443940149772542, 1.0, 0.5743491774985174}, 1);
  r->setProgress(0.5);  // β = 0.4 + 0.6·0.5 = 0.7
  EXPECT_DOUBLE_EQ(r->beta(), 0.7);
  expectWeights(*r, {0.6155722066724582, 0.4634630567719698, 1.0, 0.37892914162759955}, 2);
  r->setProgress(1.0);  // β = 1: w ∝ 1/P
  expectWeights(*r, {0.5, 1.0 / 3.0, 1.0, 0.25}, 3);
}

TEST(PrioritizedReplay, RankImportanceWeightsHandComputed) {
  // 4 of 6 slots filled (N = 4). α = 1 and δ = {2, -1, 0.5, 3}: ranks
  // {2, 3, 4, 1}, p = 1/rank, Σp = 25/12,
  // P = {6/25, 4/25, 3/25, 12/25} = {0.24, 0.16, 0.12, 0.48}.
  // w_i = (P_i / P_min)^-β with P_min = 0.12: ratios {2, 4/3, 1, 4}.
  auto r = makeReplay({6, "rank", 1.0, 0.4, 1e-3, 0.0});
  fill(*r, 0, 4);
  update(*r, iota(4), {2.0, -1.0, 0.5, 3.0});
  const std::size_t rank[] = {2, 3, 4, 1};
  const double p[] = {0.24, 0.16, 0.12, 0.48};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r->rankOf(i), rank[i]);
    EXPECT_NEAR(r->probability(i), p[i], 1e-15);
  }
  // β = 0.4: {2^-0.4, (4/3)^-0.4, 1, 4^-0.4}
  expectWeights(*r, {0.757858283255199, 0.8913012289830017, 1.0, 0.5743491774985174}, 4);
  r->setProgress(0.5);  // β = 0.7
  expectWeights(*r, {0.6155722066724582, 0.8176037681770133, 1.0, 0.37892914162759955}, 5);
  r->setProgress(1.0);
  expectWeights(*r, {0.5, 0.75, 1.0, 0.25}, 6);
}

TEST(PrioritizedReplay, BetaAnnealsLinearlyToOneAndClamps) {
  for (const char* variant : {"proportional", "rank"}) {
    auto r = makeReplay({8, variant, 0.6, 0.2, 1e-3, 0.0});
    EXPECT_DOUBLE_EQ(r->beta(), 0.2);
    r->setProgress(0.25);
    EXPECT_DOUBLE_EQ(r->beta(), 0.4);
    r->setProgress(0.5);
    EXPECT_DOUBLE_EQ(r->beta(), 0.6);
    r->setProgress(1.0);
    EXPECT_DOUBLE_EQ(r->beta(), 1.0);
    r->setProgress(1.5);
    EXPECT_DOUBLE_EQ(r->beta(), 1.0);
    r->setProgress(-0.5);
    EXPECT_DOUBLE_EQ(r->beta(), 0.2);
    // Weights are normalised by the largest: the least likely sample gets 1,
    // every other less.
    fill(*r, 0, 8);
    update(*r, iota(8), {0.5, 0.9, 1.3, 0.1, 1.7, 2.1, 2.5, 2.9});  // slot 3 least likely
    r->setProgress(0.3);
    Rng rng(7);
    Batch b;
    bool saw_least = false;
    for (int i = 0; i < 30; ++i) {
      r->sample(16, rng, b);
      for (int k = 0; k < b.size(); ++k) {
        const std::size_t slot = b.indices[static_cast<std::size_t>(k)];
        if (slot == 3) {
          EXPECT_DOUBLE_EQ(b.weights(k), 1.0) << variant;
          saw_least = true;
        } else {
          EXPECT_LT(b.weights(k), 1.0) << variant;
          EXPECT_GT(b.weights(k), 0.0) << variant;
        }
      }
    }
    EXPECT_TRUE(saw_least) << variant;
  }
}

// ============================================================================
// updatePriorities and new samples
// ============================================================================

TEST(PrioritizedReplay, ProportionalUpdatesAndMaxPriorityForNewSamples) {
  // ε = 0.5, α = 0.5: δ = 3.5 gives p = 4, p^α = 2.
  auto r = makeReplay({10, "proportional", 0.5, 0.4, 0.5, 0.0});
  fill(*r, 0, 10);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_NEAR(r->probability(i), 0.1, 1e-15);  // all at 1
  update(*r, {3}, {3.5});
  EXPECT_NEAR(r->probability(3), 2.0 / 11.0, 1e-15);
  EXPECT_NEAR(r->probability(4), 1.0 / 11.0, 1e-15);
  std::vector<double> expected(10, 1.0 / 11.0);
  expected[3] = 2.0 / 11.0;
  const double chi = chiSquare(sampleCounts(*r, 301, 3000, 32), expected);
  report("proportional after one update", chi, 9, kChi2Crit9);
  EXPECT_LT(chi, kChi2Crit9);
  // A new sample (overwriting slot 0) enters at the largest priority, 4.
  r->add(transition(10));
  EXPECT_NEAR(r->probability(0), 2.0 / 12.0, 1e-15);
  EXPECT_NEAR(r->probability(3), 2.0 / 12.0, 1e-15);
  // ... and still does after that priority is lowered: the maximum is a
  // running maximum.
  update(*r, {3}, {-0.5});  // p = 1
  r->add(transition(11));   // slot 1
  EXPECT_NEAR(r->probability(1), 2.0 / 12.0, 1e-15);
  EXPECT_NEAR(r->probability(3), 1.0 / 12.0, 1e-15);
  // Duplicate indices: the last one wins.
  update(*r, {5, 5}, {3.5, 0.5});  // p = 1
  EXPECT_NEAR(r->probability(5), 1.0 / 12.0, 1e-15);
  // The clip bounds priorities.
  auto clipped = makeReplay({4, "proportional", 1.0, 0.4, 0.5, 2.0});
  fill(*clipped, 0, 4);  // new samples at min(1, clip) = 1
  update(*clipped, {0}, {100.0});
  EXPECT_NEAR(clipped->probability(0), 2.0 / 5.0, 1e-15);
}

// Every stored slot's rank, 1..size(), as a vector by slot.
std::vector<std::size_t> allRanks(const PrioritizedReplay& r) {
  std::vector<std::size_t> ranks;
  for (std::size_t i = 0; i < r.size(); ++i) ranks.push_back(r.rankOf(i));
  return ranks;
}

TEST(PrioritizedReplay, RankUpdatesAndNewSamplesAtRankOne) {
  auto r = makeReplay({6, "rank", 0.6, 0.4, 1e-3, 0.0});
  fill(*r, 0, 6);
  // All at the same (initial) priority: the newest first.
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{6, 5, 4, 3, 2, 1}));
  update(*r, {0}, {10.0});
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{1, 6, 5, 4, 3, 2}));
  double z = 0.0;
  for (int k = 1; k <= 6; ++k) z += std::pow(k, -0.6);
  EXPECT_NEAR(r->probability(0), 1.0 / z, 1e-14);
  EXPECT_NEAR(r->probability(1), std::pow(6.0, -0.6) / z, 1e-14);
  update(*r, {0, 2}, {0.0, -0.5});  // both below the others' initial priority
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{6, 4, 5, 3, 2, 1}));
  // A new sample (slot 0) enters at rank 1, at the running maximum (10).
  r->add(transition(6));
  EXPECT_EQ(r->rankOf(0), 1u);
  EXPECT_NEAR(r->probability(0), 1.0 / z, 1e-14);
  update(*r, {1, 2, 3, 4, 5}, {1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{1, 6, 5, 4, 3, 2}));
  r->add(transition(7));  // slot 1, at rank 1 again, although nothing is at 10 any more
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{2, 1, 6, 5, 4, 3}));
  const std::vector<double> expected = rankProbabilities({2, 1, 6, 5, 4, 3}, 0.6);
  const double chi = chiSquare(sampleCounts(*r, 401, 3000, 32), expected);
  report("rank after updates and adds (6 slots)", chi, 5, kChi2Crit5);
  EXPECT_LT(chi, kChi2Crit5);
}

TEST(PrioritizedReplay, RanksStayExactUnderManyUpdatesAndOverwrites) {
  // The rank order is exact at all times (no periodic re-sort), so after
  // every round it must equal a from-scratch sort of the priorities, with
  // ties (new samples at the running maximum) going to the most recent.
  const double alpha = 0.6, epsilon = 1e-3;
  const std::size_t n = 50;
  auto r = makeReplay({static_cast<std::int64_t>(n), "rank", alpha, 0.4, epsilon, 0.0});
  std::vector<double> prio(n, 0.0);
  std::vector<long> stamp(n, 0);
  long clock = 0;
  double max_priority = 1.0;
  int next_id = 0;
  std::size_t next_slot = 0;
  auto add = [&] {
    r->add(transition(next_id++));
    prio[next_slot] = max_priority;
    stamp[next_slot] = ++clock;
    next_slot = (next_slot + 1) % n;
  };
  for (std::size_t i = 0; i < n; ++i) add();
  Rng rng(21), draw(22);
  Batch b;
  for (int round = 0; round < 400; ++round) {
    r->sample(16, draw, b);
    std::vector<double> td(16);
    for (double& d : td) d = 2.0 * rng.normal();
    update(*r, b.indices, td);
    for (std::size_t k = 0; k < 16; ++k) {
      const std::size_t s = b.indices[k];
      prio[s] = std::fabs(td[k]) + epsilon;
      stamp[s] = ++clock;
      max_priority = std::max(max_priority, prio[s]);
    }
    if (round % 3 == 0) add();
    if (round % 50 == 7) {
      add();
      add();
    }
    std::vector<std::size_t> order = iota(n);
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return prio[x] > prio[y] || (prio[x] == prio[y] && stamp[x] > stamp[y]);
    });
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(r->rankOf(order[k]), k + 1) << "round " << round;
    // The largest priority has the largest probability.
    std::size_t most_likely = 0;
    for (std::size_t s = 1; s < n; ++s)
      if (r->probability(s) > r->probability(most_likely)) most_likely = s;
    ASSERT_EQ(most_likely, order[0]) << "round " << round;
  }
  // And sampling follows the ranks as they now stand.
  std::vector<int> rank(n);
  for (std::size_t s = 0; s < n; ++s) rank[s] = static_cast<int>(r->rankOf(s));
  const double chi = chiSquare(sampleCounts(*r, 501, 3125, 32), rankProbabilities(rank, alpha));
  report("rank after 400 rounds of updates (50 slots)", chi, 49, kChi2Crit49);
  EXPECT_LT(chi, kChi2Crit49);
}

// ============================================================================
// Wrap-around at capacity
// ============================================================================

void expectWrapAround(PrioritizedReplay& r) {
  // Ids 0..4 in slots 0..4, then 5 and 6 overwrite slots 0 and 1.
  fill(r, 0, 5);
  update(r, iota(5), {0.0, 0.0, 2.0, 3.0, 1.0});  // slots 0 and 1 nearly never drawn
  fill(r, 5, 2);
  EXPECT_EQ(r.size(), 5u);
  double total = 0.0;
  for (std::size_t i = 0; i < 5; ++i) total += r.probability(i);
  EXPECT_NEAR(total, 1.0, 1e-12);
  Rng rng(31);
  Batch b;
  std::set<int> seen;
  for (int i = 0; i < 200; ++i) {
    r.sample(16, rng, b);
    for (int k = 0; k < b.size(); ++k) {
      const std::size_t slot = b.indices[static_cast<std::size_t>(k)];
      EXPECT_LT(slot, 5u);
      const int id = idOf(b, k);
      EXPECT_EQ(slot, static_cast<std::size_t>(id % 5));
      EXPECT_EQ(b.observations(0, k), id);
      seen.insert(id);
    }
  }
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4, 5, 6}));
  // Many more: the size stays at the capacity, probabilities still sum to 1.
  fill(r, 7, 23);
  EXPECT_EQ(r.size(), 5u);
  total = 0.0;
  for (std::size_t i = 0; i < 5; ++i) total += r.probability(i);
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(PrioritizedReplay, ProportionalWrapAroundOverwritesTheOldest) {
  const double alpha = 0.6, eps = 1e-3;
  auto r = makeReplay({5, "proportional", alpha, 0.4, eps, 0.0});
  fill(*r, 0, 5);
  update(*r, iota(5), {0.0, 0.0, 2.0, 3.0, 1.0});
  fill(*r, 5, 2);
  // Slots 0 and 1 now hold new samples, at the maximum priority 3 + ε, not
  // the old ones' ε.
  std::vector<double> q = {std::pow(3 + eps, alpha), std::pow(3 + eps, alpha),
                           std::pow(2 + eps, alpha), std::pow(3 + eps, alpha),
                           std::pow(1 + eps, alpha)};
  const std::vector<double> expected = normalised(q);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(r->probability(i), expected[i], 1e-12) << i;
  const double chi = chiSquare(sampleCounts(*r, 32, 3125, 32), expected);
  report("proportional after wrap-around", chi, 4, kChi2Crit4);
  EXPECT_LT(chi, kChi2Crit4);
  auto fresh = makeReplay({5, "proportional", alpha, 0.4, eps, 0.0});
  expectWrapAround(*fresh);
}

TEST(PrioritizedReplay, RankWrapAroundOverwritesTheOldest) {
  auto r = makeReplay({5, "rank", 0.6, 0.4, 1e-3, 0.0});
  fill(*r, 0, 5);
  update(*r, iota(5), {0.0, 0.0, 2.0, 3.0, 1.0});
  // Ties (slots 0 and 1) go to the most recently updated: slot 1.
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{5, 4, 2, 1, 3}));
  fill(*r, 5, 2);  // slots 0 and 1 re-enter at the top, the newest first
  EXPECT_EQ(allRanks(*r), (std::vector<std::size_t>{2, 1, 4, 3, 5}));
  const std::vector<double> expected = rankProbabilities({2, 1, 4, 3, 5}, 0.6);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(r->probability(i), expected[i], 1e-12) << i;
  const double chi = chiSquare(sampleCounts(*r, 33, 3125, 32), expected);
  report("rank after wrap-around", chi, 4, kChi2Crit4);
  EXPECT_LT(chi, kChi2Crit4);
  auto fresh = makeReplay({5, "rank", 0.6, 0.4, 1e-3, 0.0});
  expectWrapAround(*fresh);
  // Ranks are a permutation of 1..5 after all those overwrites.
  std::vector<std::size_t> ranks = allRanks(*fresh);
  std::sort(ranks.begin(), ranks.end());
  EXPECT_EQ(ranks, (std::vector<std::size_t>{1, 2, 3, 4, 5}));
}

// ============================================================================
// Errors, determinism, allocation
// ============================================================================

TEST(PrioritizedReplay, BadUpdatesThrowAndChangeNothing) {
  for (const char* variant : {"proportional", "rank"}) {
    SCOPED_TRACE(variant);
    auto r = makeReplay({8, variant, 0.6, 0.4, 1e-3, 0.0});
    fill(*r, 0, 3);
    update(*r, {0, 1, 2}, {0.5, 1.5, 1.0});
    const std::vector<double> before = {r->probability(0), r->probability(1), r->probability(2)};
    EXPECT_THROW(update(*r, {0, 1}, {1.0}), std::invalid_argument);
    EXPECT_THROW(update(*r, {0, 5}, {4.0, 4.0}), std::out_of_range);  // slot 5 holds nothing
    EXPECT_THROW(update(*r, {0, 1}, {4.0, std::nan("")}), std::invalid_argument);
    EXPECT_THROW(update(*r, {0, 1}, {4.0, std::numeric_limits<double>::infinity()}),
                 std::invalid_argument);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r->probability(i), before[i]) << i;
    // The rejected 4.0 did not raise the maximum priority either: a new
    // sample enters at 1.5 + ε, below a later 3 + ε.
    r->add(transition(3));
    if (r->variant() == PrioritizedReplay::Variant::Proportional) {
      EXPECT_EQ(r->probability(3), r->probability(1));
    } else {
      update(*r, {0}, {3.0});
      EXPECT_EQ(r->rankOf(0), 1u);
      EXPECT_EQ(r->rankOf(3), 2u);
    }
  }
  auto r = makeReplay({4, "proportional", 10.0, 0.4, 1e-3, 0.0});
  fill(*r, 0, 2);
  EXPECT_THROW(update(*r, {0}, {1e40}), std::invalid_argument);  // p^α overflows
  EXPECT_EQ(r->probability(0), 0.5);
  auto proportional = makeReplay({4, "proportional", 0.6, 0.4, 1e-3, 0.0});
  proportional->add(transition(0));
  EXPECT_THROW(static_cast<void>(proportional->rankOf(0)), std::logic_error);
}

TEST(PrioritizedReplay, SampleFromEmptyOrWithBadBatchSizeThrows) {
  for (const char* variant : {"proportional", "rank"}) {
    auto r = makeReplay({4, variant, 0.6, 0.4, 1e-3, 0.0});
    Rng rng(1);
    Batch b;
    EXPECT_THROW(r->sample(4, rng, b), std::logic_error) << variant;
    r->add(transition(0));
    EXPECT_THROW(r->sample(0, rng, b), std::invalid_argument) << variant;
    r->sample(3, rng, b);
    EXPECT_EQ(b.size(), 3);
    for (std::size_t index : b.indices) EXPECT_EQ(index, 0u);
    EXPECT_EQ(b.weights, Eigen::VectorXd::Ones(3));
  }
}

TEST(PrioritizedReplay, SamplingIsDeterministicForASeed) {
  for (const char* variant : {"proportional", "rank"}) {
    auto r = makeReplay({20, variant, 0.6, 0.4, 1e-3, 0.0});
    fill(*r, 0, 20);
    update(*r, iota(20), scrambledTdErrors(20));
    Rng a(9), c(9), d(10);
    Batch ba, bc, bd;
    r->sample(16, a, ba);
    r->sample(16, c, bc);
    r->sample(16, d, bd);
    EXPECT_EQ(ba.indices, bc.indices) << variant;
    EXPECT_EQ(ba.weights, bc.weights) << variant;
    EXPECT_NE(ba.indices, bd.indices) << variant;
  }
}

TEST(PrioritizedReplay, SampleUpdateAndAddDoNotAllocateOnceSized) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  for (const char* variant : {"proportional", "rank"}) {
    auto r = makeReplay({100, variant, 0.6, 0.4, 1e-3, 0.0});
    fill(*r, 0, 100);
    Rng rng(5);
    Batch b;
    r->sample(64, rng, b);
    const Eigen::VectorXd td = Eigen::VectorXd::LinSpaced(64, -2.0, 3.0);
    const Transition t = transition(7);
    std::size_t allocations = 0;
    {
      qplan::test::AllocationScope scope;
      for (int i = 0; i < 10; ++i) {
        r->sample(64, rng, b);
        r->updatePriorities(b.indices, td);
        r->add(t);
      }
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0u) << variant;
  }
}

}  // namespace
}  // namespace qplan::plugins
