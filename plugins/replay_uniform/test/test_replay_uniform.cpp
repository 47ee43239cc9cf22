// The uniform ring-buffer replay memory.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "alloc_counter.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "qplan/state_file.hpp"
#include "qplan/temp_dir.hpp"
#include "uniform_replay.hpp"

namespace qplan::plugins {
namespace {

constexpr int kDim = 3;

// A transition whose every field encodes `id`, so a sample can be traced back.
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

std::unique_ptr<UniformReplay> makeReplay(std::int64_t capacity) {
  auto r = std::make_unique<UniformReplay>();
  Params p("replay");
  p.set("capacity", capacity);
  r->configure(p, kDim);
  return r;
}

// Checks that sample k of `b` is, field by field, the transition it claims.
void expectConsistent(const Batch& b, int k) {
  const int id = static_cast<int>(std::lround(b.rewards(k) - 100.0));
  const Transition t = transition(id);
  EXPECT_EQ(b.observations.col(k), t.observation);
  EXPECT_EQ(b.next_observations.col(k), t.next_observation);
  EXPECT_EQ(b.actions(k), t.action);
  EXPECT_EQ(b.terminated(k), t.terminated ? 1.0 : 0.0);
  EXPECT_EQ(b.next_masks[static_cast<std::size_t>(k)], t.next_mask);
}

TEST(UniformReplay, CapacityAndSize) {
  auto r = makeReplay(5);
  EXPECT_EQ(r->capacity(), 5u);
  EXPECT_EQ(r->size(), 0u);
  EXPECT_FALSE(r->specs().prioritised);
  for (int i = 0; i < 3; ++i) r->add(transition(i));
  EXPECT_EQ(r->size(), 3u);
  for (int i = 3; i < 12; ++i) r->add(transition(i));
  EXPECT_EQ(r->size(), 5u);  // never more than the capacity
  EXPECT_EQ(r->capacity(), 5u);
}

TEST(UniformReplay, DefaultCapacityWrittenBack) {
  UniformReplay r;
  Params p("replay");
  r.configure(p, kDim);
  EXPECT_EQ(r.capacity(), 20000u);
  EXPECT_EQ(p.getInt("capacity"), 20000);
}

TEST(UniformReplay, WrapAroundOverwritesTheOldest) {
  auto r = makeReplay(5);
  for (int i = 0; i < 7; ++i) r->add(transition(i));
  // Ids 0 and 1 were overwritten by 5 and 6 (slots 0 and 1); 2, 3, 4 remain
  // in slots 2, 3, 4.
  Rng rng(1);
  Batch b;
  std::set<int> seen;
  for (int draw = 0; draw < 50; ++draw) {
    r->sample(16, rng, b);
    for (int k = 0; k < b.size(); ++k) {
      const int id = static_cast<int>(std::lround(b.rewards(k) - 100.0));
      seen.insert(id);
      EXPECT_EQ(b.indices[static_cast<std::size_t>(k)], static_cast<std::size_t>(id % 5));
      expectConsistent(b, k);
    }
  }
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4, 5, 6}));
  // Three more: 7, 8, 9 replace 2, 3, 4.
  for (int i = 7; i < 10; ++i) r->add(transition(i));
  seen.clear();
  for (int draw = 0; draw < 50; ++draw) {
    r->sample(16, rng, b);
    for (int k = 0; k < b.size(); ++k)
      seen.insert(static_cast<int>(std::lround(b.rewards(k) - 100.0)));
  }
  EXPECT_EQ(seen, (std::set<int>{5, 6, 7, 8, 9}));
}

TEST(UniformReplay, SampleFillsTheBatch) {
  auto r = makeReplay(10);
  for (int i = 0; i < 4; ++i) r->add(transition(i));
  Rng rng(2);
  Batch b;
  r->sample(32, rng, b);
  EXPECT_EQ(b.size(), 32);
  EXPECT_EQ(b.observations.rows(), kDim);
  EXPECT_EQ(b.observations.cols(), 32);
  EXPECT_EQ(b.next_observations.cols(), 32);
  EXPECT_EQ(b.rewards.size(), 32);
  EXPECT_EQ(b.terminated.size(), 32);
  EXPECT_EQ(b.next_masks.size(), 32u);
  EXPECT_EQ(b.indices.size(), 32u);
  EXPECT_EQ(b.weights, Eigen::VectorXd::Ones(32));
  for (int k = 0; k < 32; ++k) {
    EXPECT_LT(b.indices[static_cast<std::size_t>(k)], r->size());  // only filled slots
    expectConsistent(b, k);
  }
  // Resampling with another batch size resizes.
  r->sample(5, rng, b);
  EXPECT_EQ(b.size(), 5);
  EXPECT_EQ(b.weights, Eigen::VectorXd::Ones(5));
}

TEST(UniformReplay, TerminatedIsStoredAsOneOrZero) {
  auto r = makeReplay(2);
  Transition t = transition(0);
  t.terminated = true;
  t.reward = 1.0;
  r->add(t);
  t.terminated = false;
  t.reward = 2.0;
  r->add(t);
  Rng rng(3);
  Batch b;
  int ones = 0, zeros = 0;
  for (int draw = 0; draw < 20; ++draw) {
    r->sample(8, rng, b);
    for (int k = 0; k < 8; ++k) {
      if (b.rewards(k) == 1.0) {
        EXPECT_EQ(b.terminated(k), 1.0);
        ++ones;
      } else {
        EXPECT_EQ(b.rewards(k), 2.0);
        EXPECT_EQ(b.terminated(k), 0.0);
        ++zeros;
      }
    }
  }
  EXPECT_GT(ones, 0);
  EXPECT_GT(zeros, 0);
}

TEST(UniformReplay, EveryStoredItemIsSampledRoughlyUniformly) {
  const int capacity = 50;
  auto r = makeReplay(capacity);
  for (int i = 0; i < capacity; ++i) r->add(transition(i));
  Rng rng(4);
  Batch b;
  std::vector<int> counts(capacity, 0);
  const int batches = 400, batch = 32;  // 12800 draws, 256 expected per slot
  for (int draw = 0; draw < batches; ++draw) {
    r->sample(batch, rng, b);
    for (std::size_t index : b.indices) ++counts[index];
  }
  double chi = 0.0;
  const double expected = batches * batch / static_cast<double>(capacity);
  for (int c : counts) {
    EXPECT_GT(c, 0);
    chi += (c - expected) * (c - expected) / expected;
  }
  // χ² with 49 degrees of freedom: the 0.1% critical value is 85.4.
  EXPECT_LT(chi, 85.4);
}

TEST(UniformReplay, SamplingIsDeterministicForASeed) {
  auto r = makeReplay(20);
  for (int i = 0; i < 20; ++i) r->add(transition(i));
  Rng a(9), c(9), d(10);
  Batch ba, bc, bd;
  r->sample(16, a, ba);
  r->sample(16, c, bc);
  r->sample(16, d, bd);
  EXPECT_EQ(ba.indices, bc.indices);
  EXPECT_NE(ba.indices, bd.indices);
}

TEST(UniformReplay, SampleDoesNotAllocateOnceSized) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  auto r = makeReplay(100);
  for (int i = 0; i < 100; ++i) r->add(transition(i));
  Rng rng(5);
  Batch b;
  r->sample(64, rng, b);
  std::size_t allocations = 0;
  {
    qplan::test::AllocationScope scope;
    for (int i = 0; i < 10; ++i) r->sample(64, rng, b);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(UniformReplay, BadParams) {
  for (std::int64_t capacity : {0, -5}) {
    UniformReplay r;
    Params p("replay.yaml");
    p.set("capacity", capacity);
    try {
      r.configure(p, kDim);
      ADD_FAILURE() << "capacity " << capacity << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("capacity"), std::string::npos) << e.what();
    }
  }
  UniformReplay r;
  Params p("replay.yaml");
  p.set("capacity", "many");
  EXPECT_THROW(r.configure(p, kDim), ConfigError);
  Params ok("replay.yaml");
  EXPECT_THROW(r.configure(ok, 0), std::invalid_argument);
}

TEST(UniformReplay, AddWithWrongObservationSizeThrows) {
  auto r = makeReplay(4);
  Transition t = transition(1);
  t.observation = Eigen::VectorXd::Zero(kDim + 1);
  EXPECT_THROW(r->add(t), std::invalid_argument);
  t = transition(1);
  t.next_observation = Eigen::VectorXd::Zero(kDim - 1);
  EXPECT_THROW(r->add(t), std::invalid_argument);
  EXPECT_EQ(r->size(), 0u);  // nothing stored
}

TEST(UniformReplay, SampleFromEmptyThrows) {
  auto r = makeReplay(4);
  Rng rng(1);
  Batch b;
  EXPECT_THROW(r->sample(4, rng, b), std::logic_error);
}

}  // namespace
}  // namespace qplan::plugins

namespace qplan::plugins {
namespace {

// A transition with CrowdNav's 81 actions, bits set in both words.
Transition wideTransition(int id) {
  Transition t = transition(id);
  t.next_mask = ActionMask::fromBits(81, static_cast<std::uint64_t>(id) | (1ULL << 63));
  t.next_mask.set(64 + id % 17, true);
  return t;
}

TEST(UniformReplay, MasksOfMoreThanSixtyFourActionsRoundTrip) {
  auto r = makeReplay(8);
  for (int i = 0; i < 6; ++i) r->add(i % 2 ? wideTransition(i) : transition(i));
  Rng rng(4);
  Batch b;
  r->sample(64, rng, b);
  std::set<int> seen;
  for (int k = 0; k < b.size(); ++k) {
    const int id = static_cast<int>(std::lround(b.rewards(k) - 100.0));
    seen.insert(id);
    const Transition t = id % 2 ? wideTransition(id) : transition(id);
    EXPECT_EQ(b.next_masks[static_cast<std::size_t>(k)], t.next_mask) << id;
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(UniformReplay, CheckpointsKeepWideMasksAndNarrowOnesInTheirOldFormat) {
  const TempDir dir("qplan_replay_wide");
  auto narrow = makeReplay(4);
  for (int i = 0; i < 3; ++i) narrow->add(transition(i));
  narrow->saveCheckpoint(dir.file("narrow.state"));
  // A ring of masks of at most 64 actions writes what it wrote before wide
  // masks existed, so older checkpoints and newer ones read alike.
  const StateReader narrow_file(dir.file("narrow.state"), "replay_uniform");
  EXPECT_THROW(narrow_file.getArray("ring.mask_wide", 3 * 6), FileFormatError);

  auto wide = makeReplay(4);
  for (int i = 0; i < 6; ++i) wide->add(wideTransition(i));  // wraps: ids 4, 5, 2, 3
  wide->saveCheckpoint(dir.file("wide.state"));
  auto restored = makeReplay(4);
  restored->loadCheckpoint(dir.file("wide.state"));
  Rng rng_a(9), rng_b(9);
  Batch a, b;
  wide->sample(32, rng_a, a);
  restored->sample(32, rng_b, b);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.next_masks, b.next_masks);
  for (int k = 0; k < b.size(); ++k) {
    const int id = static_cast<int>(std::lround(b.rewards(k) - 100.0));
    EXPECT_EQ(b.next_masks[static_cast<std::size_t>(k)], wideTransition(id).next_mask) << id;
  }
  // The narrow checkpoint loads into a buffer that held wide masks, and back.
  restored->loadCheckpoint(dir.file("narrow.state"));
  restored->sample(16, rng_b, b);
  for (int k = 0; k < b.size(); ++k) expectConsistent(b, k);
}

}  // namespace
}  // namespace qplan::plugins
