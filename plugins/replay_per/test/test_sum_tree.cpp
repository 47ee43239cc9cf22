// The B-ary SumTree (sum_tree.hpp): invariants for several fan-outs and
// capacities that are not multiples of the fan-out, batched against
// one-by-one updates, and the proportional buffer's checkpoint format.
// Every random draw uses a fixed seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

#include "prioritized_replay.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "qplan/state_file.hpp"
#include "sum_tree.hpp"

namespace qplan::plugins {
namespace {

// The leaf a correct search returns for `mass`: the first non-zero leaf whose
// prefix range [prefix, prefix + leaf) holds it, or the last non-zero leaf for
// a mass at or past the total (exact for integer-valued leaves).
template <class T>
std::size_t bruteForceFind(const std::vector<T>& leaf, T mass) {
  T prefix = 0;
  std::size_t last_nonzero = 0;
  for (std::size_t j = 0; j < leaf.size(); ++j) {
    if (leaf[j] > 0) {
      if (mass < prefix + leaf[j]) return j;
      last_nonzero = j;
    }
    prefix += leaf[j];
  }
  return last_nonzero;
}

// Integer-valued double leaves (every partial sum exact), many zeros, on a
// capacity that is not a multiple of the fan-out: every integer mass and a
// point inside each unit finds the brute-force leaf, including the last
// leaf, and never a zero or padding leaf.
template <std::size_t B>
void expectPrefixSearchMatchesBruteForce(std::size_t capacity, std::uint64_t seed) {
  SCOPED_TRACE("fan-out " + std::to_string(B) + ", capacity " + std::to_string(capacity));
  SumTree<double, B> t(capacity);
  std::vector<double> leaf(capacity, 0.0);
  Rng rng(seed);
  for (std::size_t i = 0; i < capacity; ++i) {
    leaf[i] = rng.bernoulli(0.4) ? 0.0 : static_cast<double>(rng.uniformInt(1, 5));
    t.set(i, leaf[i]);
  }
  leaf.back() = 3.0;  // the last leaf is drawable
  t.set(capacity - 1, 3.0);
  const double total = std::accumulate(leaf.begin(), leaf.end(), 0.0);
  ASSERT_EQ(t.total(), total);
  for (double m = 0.0; m < total; m += 1.0) {
    for (double mass : {m, m + 0.5}) {
      const std::size_t found = t.find(mass);
      ASSERT_EQ(found, bruteForceFind(leaf, mass)) << "mass " << mass;
      ASSERT_GT(leaf[found], 0.0) << "mass " << mass;
    }
  }
  EXPECT_EQ(t.find(std::nextafter(total, 0.0)), capacity - 1);
  EXPECT_EQ(t.find(total), capacity - 1);         // at the total: still the last leaf
  EXPECT_EQ(t.find(total + 10.0), capacity - 1);  // and past it
}

TEST(SumTreeBAry, PrefixSearchFindsTheRightLeafForEveryFanOut) {
  expectPrefixSearchMatchesBruteForce<2>(37, 1);
  expectPrefixSearchMatchesBruteForce<4>(61, 2);
  expectPrefixSearchMatchesBruteForce<8>(1001, 3);  // the default for double
  expectPrefixSearchMatchesBruteForce<8>(9, 4);     // one full node and one leaf
  expectPrefixSearchMatchesBruteForce<8>(513, 5);   // one past 8^3: a fourth level
  expectPrefixSearchMatchesBruteForce<16>(300, 6);
}

TEST(SumTreeBAry, LevelsAndCapacityNotAMultipleOfTheFanOut) {
  EXPECT_EQ(SumTree<double>(1).levels(), 1u);
  EXPECT_EQ(SumTree<double>(8).levels(), 1u);
  EXPECT_EQ(SumTree<double>(9).levels(), 2u);
  EXPECT_EQ(SumTree<double>(64).levels(), 2u);
  EXPECT_EQ(SumTree<double>(65).levels(), 3u);
  EXPECT_EQ(SumTree<double>(20000).levels(), 5u);   // 8^4 < 20000 <= 8^5
  EXPECT_EQ((SumTree<float>(20000).levels()), 4u);  // 16 floats a node
  // Leaves past the capacity are padding: out of range and never found.
  SumTree<double> t(13);
  EXPECT_THROW(t.set(13, 1.0), std::out_of_range);
  EXPECT_THROW(static_cast<void>(t.get(13)), std::out_of_range);
  for (std::size_t i = 0; i < 13; ++i) t.set(i, 1.0);
  for (int k = 0; k < 200; ++k) EXPECT_LT(t.find(k * 0.07), 13u);
  EXPECT_EQ(t.find(12.5), 12u);
}

TEST(SumTreeBAry, CapacityOneWithBatchesAndMinimumLeaf) {
  SumTree<double> t(1);
  EXPECT_EQ(t.total(), 0.0);
  EXPECT_EQ(t.find(0.3), 0u);  // total 0: leaf 0
  const std::size_t zero = 0;
  const double values[] = {4.0, 0.5};
  const std::size_t twice[] = {0, 0};
  t.setBatch(twice, values, 2);  // the last value wins
  EXPECT_EQ(t.get(0), 0.5);
  EXPECT_EQ(t.total(), 0.5);
  EXPECT_EQ(t.minimum(), 0.5);
  EXPECT_EQ(t.minimumLeaf(), 0u);
  std::size_t out = 7;
  const double mass = 0.25;
  t.findBatch(&mass, 1, &out);
  EXPECT_EQ(out, 0u);
  t.set(zero, 0.0);
  EXPECT_EQ(t.total(), 0.0);
  EXPECT_EQ(t.minimum(), 0.0);
}

TEST(SumTreeBAry, RootEqualsTheSumOfLeavesWithinTheDocumentedTolerance) {
  // Positive leaves of many magnitudes: the root is within levels() · ε
  // (relative) of the exact sum, here accumulated in long double.
  const std::size_t n = 20000;
  SumTree<double> t(n);
  Rng rng(21);
  long double exact = 0.0L;
  std::vector<double> leaf(n);
  for (std::size_t i = 0; i < n; ++i) {
    leaf[i] = std::exp(8.0 * rng.uniform01() - 4.0);
    exact += leaf[i];
    t.set(i, leaf[i]);
  }
  const double tolerance = static_cast<double>(t.levels()) * std::numeric_limits<double>::epsilon();
  EXPECT_LE(std::fabs(static_cast<double>((t.total() - exact) / exact)), tolerance);
  // The same for float leaves, within their own ε.
  SumTree<float> f(n);
  long double exact_f = 0.0L;
  for (std::size_t i = 0; i < n; ++i) {
    f.set(i, static_cast<float>(leaf[i]));
    exact_f += static_cast<float>(leaf[i]);
  }
  EXPECT_LE(std::fabs(static_cast<double>((f.total() - exact_f) / exact_f)),
            static_cast<double>(f.levels()) * std::numeric_limits<float>::epsilon());
  // Every leaf's probability mass is found: the descent ends in a leaf whose
  // (recomputed) prefix range holds the mass, up to that rounding.
  double prefix = 0.0;
  for (std::size_t i = 0; i < n; i += 97) {
    const double mid = prefix + 0.5 * leaf[i];
    EXPECT_EQ(t.find(mid), i) << i;
    for (std::size_t j = i; j < std::min(n, i + 97); ++j) prefix += leaf[j];
  }
}

TEST(SumTreeBAry, BatchedUpdatesEqualOneByOneUpdatesBitForBit) {
  const std::size_t n = 5003;  // not a multiple of 8; three levels below the root
  SumTree<double> batched(n), single(n), rebuilt(n);
  Rng rng(31);
  std::vector<std::size_t> indices(256);
  std::vector<double> values(256);
  for (int round = 0; round < 60; ++round) {
    for (std::size_t k = 0; k < indices.size(); ++k) {
      // Clustered and repeated indices, zeros and tiny and huge values.
      indices[k] = rng.bernoulli(0.2) ? indices[k / 2] : rng.uniformIndex(n);
      const double u = rng.uniform01();
      values[k] = u < 0.1 ? 0.0 : std::exp(30.0 * u - 15.0);
    }
    batched.setBatch(indices.data(), values.data(), indices.size());
    for (std::size_t k = 0; k < indices.size(); ++k) single.set(indices[k], values[k]);
    ASSERT_EQ(batched.total(), single.total()) << round;  // bit-identical, not near
    ASSERT_EQ(batched.minimum(), single.minimum()) << round;
    ASSERT_EQ(batched.minimumLeaf(), single.minimumLeaf()) << round;
  }
  // A tree set from the final leaves in another order (as a checkpoint
  // rebuilds it) is the same tree: it is a function of its leaves.
  std::vector<std::size_t> all(n);
  std::vector<double> final_leaves(n);
  for (std::size_t i = 0; i < n; ++i) {
    all[i] = n - 1 - i;
    final_leaves[i] = single.get(n - 1 - i);
  }
  rebuilt.setBatch(all.data(), final_leaves.data(), n);
  EXPECT_EQ(rebuilt.total(), single.total());
  EXPECT_EQ(rebuilt.minimum(), single.minimum());
  std::vector<double> masses(4000);
  for (std::size_t k = 0; k < masses.size(); ++k)
    masses[k] = (static_cast<double>(k) + rng.uniform01()) * single.total() / 4000.0;
  std::vector<std::size_t> found_batched(masses.size()), found_rebuilt(masses.size());
  batched.findBatch(masses.data(), masses.size(), found_batched.data());
  rebuilt.findBatch(masses.data(), masses.size(), found_rebuilt.data());
  for (std::size_t k = 0; k < masses.size(); ++k) {
    ASSERT_EQ(found_batched[k], single.find(masses[k])) << k;
    ASSERT_EQ(found_rebuilt[k], found_batched[k]) << k;
    ASSERT_GT(single.get(found_batched[k]), 0.0) << "a zero leaf was drawn, mass " << masses[k];
  }
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(batched.get(i), single.get(i)) << i;
}

TEST(SumTreeBAry, MinimumLeafIsTheFirstOfTheSmallestSetLeaves) {
  SumTree<double> t(100);
  EXPECT_EQ(t.minimum(), std::numeric_limits<double>::infinity());
  t.set(70, 3.0);
  EXPECT_EQ(t.minimumLeaf(), 70u);  // unset leaves do not count
  t.set(20, 2.0);
  t.set(90, 2.0);
  EXPECT_EQ(t.minimumLeaf(), 20u);
  t.set(20, 5.0);  // raising the minimum moves it
  EXPECT_EQ(t.minimumLeaf(), 90u);
  EXPECT_EQ(t.minimum(), 2.0);
  t.set(5, 2.0);  // a tie: the first leaf
  EXPECT_EQ(t.minimumLeaf(), 5u);
}

TEST(SumTreeBAry, BadBatchThrowsAndChangesNothing) {
  SumTree<double> t(10);
  t.set(3, 1.5);
  const std::size_t indices[] = {1, 2, 10};
  const double values[] = {1.0, 2.0, 3.0};
  EXPECT_THROW(t.setBatch(indices, values, 3), std::out_of_range);
  const std::size_t good[] = {1, 2, 4};
  const double negative[] = {1.0, -2.0, 3.0};
  EXPECT_THROW(t.setBatch(good, negative, 3), std::invalid_argument);
  const double nan[] = {1.0, 2.0, std::nan("")};
  EXPECT_THROW(t.setBatch(good, nan, 3), std::invalid_argument);
  EXPECT_EQ(t.total(), 1.5);
  EXPECT_EQ(t.get(1), 0.0);
  EXPECT_EQ(t.minimum(), 1.5);
}

// ---- The proportional buffer's checkpoint ------------------------------------

Transition transitionWithReward(double reward) {
  Transition t;
  t.observation = Eigen::VectorXd::Constant(2, reward);
  t.next_observation = Eigen::VectorXd::Constant(2, -reward);
  t.action = 1;
  t.reward = reward;
  t.next_mask = ActionMask::all(3);
  return t;
}

std::unique_ptr<PrioritizedReplay> proportional(int capacity) {
  auto r = std::make_unique<PrioritizedReplay>();
  Params p("replay");
  p.set("capacity", capacity);
  r->configure(p, 2);
  return r;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("qplan_test_sum_tree_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(PrioritizedReplayCheckpoint, ResumeSamplesBitIdenticallyAndRejectsFormatOne) {
  auto a = proportional(300);
  Rng fill(41);
  for (int i = 0; i < 400; ++i) a->add(transitionWithReward(i));  // wraps around
  Batch batch;
  Eigen::VectorXd td(64);
  for (int round = 0; round < 5; ++round) {
    a->sample(64, fill, batch);
    for (int k = 0; k < 64; ++k) td(k) = 5.0 * fill.uniform01() - 2.0;
    a->updatePriorities(batch.indices, td);
  }
  a->setProgress(0.4);
  const std::string path = tempPath("state");
  a->saveCheckpoint(path);
  auto b = proportional(300);
  b->loadCheckpoint(path);
  Rng ra(7), rb(7);
  Batch ba, bb;
  for (int round = 0; round < 3; ++round) {
    a->sample(64, ra, ba);
    b->sample(64, rb, bb);
    ASSERT_EQ(ba.indices, bb.indices) << round;
    ASSERT_EQ(ba.weights, bb.weights) << round;  // bit for bit
    for (std::size_t i = 0; i < 300; ++i) ASSERT_EQ(a->probability(i), b->probability(i));
    a->updatePriorities(ba.indices, td);
    b->updatePriorities(bb.indices, td);
  }
  // A format 1 checkpoint (leaves p^α, no "format" key) is a clear error.
  StateWriter old("replay_per");
  old.putString("variant", "proportional");
  old.putDouble("max_priority", 1.0);
  old.putDouble("beta", 0.4);
  old.write(path);
  try {
    b->loadCheckpoint(path);
    ADD_FAILURE() << "a format 1 checkpoint loaded";
  } catch (const FileFormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("format 1"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace qplan::plugins
