// Replay buffer checks: size and capacity, intact samples, coverage (for a
// buffer that declares samples_whole_buffer), seeded sampling, allocation,
// params. Buffers hold 4-feature observations and are configured with capacity
// kDefaultReplayCapacity unless their params say otherwise.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "check_support.hpp"
#include "qplan/replay_buffer.hpp"

namespace qplan::check::detail {
namespace {

constexpr int kReplayObsDim = 4;

Params replayParams(const PluginUnderTest& p) {
  Params params = paramsOf(p);
  for (const auto& injected : injectedReplayParams(p)) params.applyOverride(injected.assignment);
  return params;
}
/// The capacity the buffer is configured with.
std::size_t configuredCapacity(const PluginUnderTest& p) {
  Params params = replayParams(p);
  return static_cast<std::size_t>(params.getInt("capacity"));
}

PluginPtr<ReplayBuffer> makeReplay(const PluginUnderTest& p, Params& params) {
  auto replay = createPlugin<ReplayBuffer>(loaderOf(p), p.plugin);
  configurePlugin(displayName(p.plugin), params, [&] { replay->configure(params, kReplayObsDim); });
  return replay;
}
PluginPtr<ReplayBuffer> makeReplay(const PluginUnderTest& p) {
  Params params = replayParams(p);
  return makeReplay(p, params);
}

/// Transition number `id`: every field encodes the id, so a sample can be
/// traced back to what was added and checked for internal consistency.
Transition transitionNumber(int id) {
  Transition t;
  t.observation = Eigen::VectorXd::Constant(kReplayObsDim, id);
  t.observation(1) = -id;
  t.next_observation = Eigen::VectorXd::Constant(kReplayObsDim, id + 0.5);
  t.action = id % 3;
  t.reward = 0.25 * id;
  t.terminated = id % 4 == 0;
  if (id % 5 == 2) {  // the widest mask, so that actions 64 and up must round-trip too
    const auto u = static_cast<std::uint64_t>(id);
    ActionMask::Words words{};
    for (int w = 0; w < ActionMask::kWords; ++w)
      words[static_cast<std::size_t>(w)] =
          (u * 0x9E3779B97F4A7C15ULL) ^ (u << (8 * w)) ^ (1ULL << 63);
    t.next_mask = ActionMask::fromWords(ActionMask::kMaxActions, words);
  } else {
    t.next_mask = ActionMask::fromBits(3, static_cast<std::uint64_t>(id % 7 + 1));
  }
  return t;
}

std::string describeMask(const ActionMask& m) {
  std::ostringstream s;
  s << m.size() << " actions, words" << std::hex;
  for (int w = 0; w < ActionMask::kWords; ++w) s << " 0x" << m.word(w);
  return s.str();
}

/// Checks a sampled batch: right size, indices in range, and every sample is
/// one intact transition among the `live` ids. Returns the ids.
std::vector<int> checkBatch(Context& ctx, const ReplayBuffer& replay, const Batch& b,
                            int batch_size, const std::set<int>& live) {
  std::vector<int> ids;
  const auto n = static_cast<std::size_t>(batch_size);
  QC_EXPECT(b.size() == batch_size, "batch size " << b.size() << ", asked for " << batch_size);
  QC_EXPECT(b.observations.rows() == kReplayObsDim,
            "observations have " << b.observations.rows() << " rows");
  QC_EXPECT(b.observations.cols() == batch_size,
            "observations have " << b.observations.cols() << " columns");
  QC_EXPECT(b.next_observations.rows() == kReplayObsDim,
            "next_observations have " << b.next_observations.rows() << " rows");
  QC_EXPECT(b.next_observations.cols() == batch_size,
            "next_observations have " << b.next_observations.cols() << " columns");
  QC_EXPECT(b.rewards.size() == batch_size, b.rewards.size() << " rewards");
  QC_EXPECT(b.terminated.size() == batch_size, b.terminated.size() << " terminated flags");
  QC_EXPECT(b.weights.size() == batch_size, b.weights.size() << " weights");
  QC_EXPECT(b.next_masks.size() == n, b.next_masks.size() << " next masks");
  QC_EXPECT(b.indices.size() == n, b.indices.size() << " indices");
  if (ctx.failed()) return ids;
  for (int i = 0; i < batch_size; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const int id = static_cast<int>(b.observations(0, i));
    const Transition t = transitionNumber(id);
    const std::string where =
        "sample " + std::to_string(i) + " (transition " + std::to_string(id) + ")";
    QC_EXPECT(live.count(id), where << " is not in the buffer");
    QC_EXPECT(bitEqual(Eigen::VectorXd(b.observations.col(i)), t.observation),
              where << ": observation mangled");
    QC_EXPECT(bitEqual(Eigen::VectorXd(b.next_observations.col(i)), t.next_observation),
              where << ": next observation mangled");
    QC_EXPECT(b.actions(i) == t.action, where << ": action " << b.actions(i));
    QC_EXPECT(b.rewards(i) == t.reward, where << ": reward " << b.rewards(i));
    QC_EXPECT(b.terminated(i) == (t.terminated ? 1.0 : 0.0),
              where << ": terminated " << b.terminated(i));
    QC_EXPECT(b.next_masks[si] == t.next_mask, where << ": next mask of "
                                                     << describeMask(b.next_masks[si]) << ", added "
                                                     << describeMask(t.next_mask));
    QC_EXPECT(b.indices[si] < replay.capacity(),
              where << ": index " << b.indices[si] << " >= capacity " << replay.capacity());
    QC_EXPECT(std::isfinite(b.weights(i)) && b.weights(i) > 0.0,
              where << ": weight " << b.weights(i));
    if (!replay.specs().prioritised) {
      QC_EXPECT(b.weights(i) == 1.0,
                where << ": weight " << b.weights(i) << " in a buffer that is not prioritised");
    }
    ids.push_back(id);
  }
  // One slot holds one transition.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (b.indices[i] == b.indices[j]) {
        QC_EXPECT(ids[i] == ids[j],
                  "slot " << b.indices[i] << " gave transitions " << ids[i] << " and " << ids[j]);
      }
  return ids;
}

void sizeAndCapacityContract(Context& ctx, const PluginUnderTest& p) {
  const std::size_t capacity = configuredCapacity(p);
  const auto replay = makeReplay(p);
  QC_ASSERT(replay->capacity() == capacity,
            "capacity() " << replay->capacity() << ", configured " << capacity);
  QC_EXPECT(replay->size() == 0u, "size() " << replay->size() << " before any add()");
  for (int id = 1; id <= static_cast<int>(3 * capacity + 5); ++id) {
    replay->add(transitionNumber(id));
    const std::size_t expected = std::min<std::size_t>(static_cast<std::size_t>(id), capacity);
    QC_EXPECT(replay->size() == expected, "size() " << replay->size() << " after " << id
                                                    << " add() calls, expected " << expected);
    QC_EXPECT(replay->capacity() == capacity,
              "capacity() " << replay->capacity() << " after " << id << " add() calls");
  }
}

void sampleFillsExactlyBatchSize(Context& ctx, const PluginUnderTest& p) {
  const std::size_t capacity = configuredCapacity(p);
  const auto replay = makeReplay(p);
  Rng rng(3);
  Batch batch;
  std::set<int> live;
  int next_id = 1;
  for (int round = 0; round < 6; ++round) {
    // Grow past capacity so that the oldest transitions are overwritten.
    for (int k = 0; k < 7; ++k) {
      replay->add(transitionNumber(next_id));
      live.insert(next_id);
      if (live.size() > capacity) live.erase(live.begin());
      ++next_id;
    }
    QC_ASSERT(replay->size() == live.size(),
              "size() " << replay->size() << ", expected " << live.size());
    for (int batch_size : {1, 5, 40}) {  // smaller and larger than size()
      const Context::Trace trace(
          ctx, "round " + std::to_string(round) + " batch " + std::to_string(batch_size));
      replay->sample(batch_size, rng, batch);  // the same Batch, resized between sizes
      checkBatch(ctx, *replay, batch, batch_size, live);
      if (ctx.failed()) return;
      Eigen::VectorXd td = Eigen::VectorXd::LinSpaced(batch_size, 0.1, 2.0);
      replay->updatePriorities(batch.indices, td);
      QC_EXPECT(replay->size() == live.size(), "size() " << replay->size()
                                                         << " after updatePriorities(), expected "
                                                         << live.size());
    }
  }
}

void sampleCoversTheWholeBuffer(Context& ctx, const PluginUnderTest& p) {
  const std::size_t capacity = configuredCapacity(p);
  const auto replay = makeReplay(p);
  if (!replay->specs().samples_whole_buffer)
    QC_SKIP(
        "does not declare specs().samples_whole_buffer (it may favour some entries, e.g. "
        "the newest)");
  for (int id = 1; id <= static_cast<int>(capacity); ++id) replay->add(transitionNumber(id));
  Rng rng(4);
  Batch batch;
  std::set<int> seen;
  // 50 batches of 16 per 16 slots: for a full buffer of capacity c, about
  // 50 c draws.
  const std::size_t rounds = 50 * ((capacity + 15) / 16);
  for (std::size_t i = 0; i < rounds; ++i) {
    replay->sample(16, rng, batch);
    for (int k = 0; k < 16; ++k) seen.insert(static_cast<int>(batch.observations(0, k)));
  }
  const bool injected = !injectedReplayParams(p).empty();
  QC_EXPECT(seen.size() == capacity,
            "some stored transitions are never sampled, yet specs().samples_whole_buffer is set: "
                << seen.size() << " of " << capacity << " seen in " << rounds
                << " batches of 16 from a full buffer (capacity=" << capacity
                << (injected ? ", set by the checker" : "") << ")");
}

void sameRngSeedGivesIdenticalBatches(Context& ctx, const PluginUnderTest& p) {
  const auto a = makeReplay(p);
  const auto b = makeReplay(p);
  for (int id = 1; id <= 23; ++id) {
    a->add(transitionNumber(id));
    b->add(transitionNumber(id));
  }
  Rng rng_a(99), rng_b(99), rng_c(100);
  Batch ba, bb, bc;
  bool any_difference = false;
  for (int round = 0; round < 5; ++round) {
    a->sample(32, rng_a, ba);
    b->sample(32, rng_b, bb);
    QC_ASSERT(bitEqual(ba.observations, bb.observations), "round " << round << ": observations");
    QC_ASSERT(bitEqual(ba.next_observations, bb.next_observations),
              "round " << round << ": next observations");
    QC_ASSERT(ba.actions == bb.actions, "round " << round << ": actions");
    QC_ASSERT(bitEqual(ba.rewards, bb.rewards), "round " << round << ": rewards");
    QC_ASSERT(bitEqual(ba.terminated, bb.terminated), "round " << round << ": terminated");
    QC_ASSERT(bitEqual(ba.weights, bb.weights), "round " << round << ": weights");
    QC_ASSERT(ba.indices == bb.indices, "round " << round << ": indices");
    QC_ASSERT(ba.next_masks == bb.next_masks, "round " << round << ": next masks");
    const Eigen::VectorXd td = ba.rewards.array() + 0.5;
    a->updatePriorities(ba.indices, td);
    b->updatePriorities(bb.indices, td);
    a->sample(32, rng_c, bc);  // another seed draws other samples
    any_difference = any_difference || bc.indices != ba.indices;
    b->sample(32, rng_c, bc);  // keep a and b in step
  }
  QC_EXPECT(any_difference, "sampling ignores the rng");
}

void sampleDoesNotAllocateOnceTheBatchIsSized(Context& ctx, const PluginUnderTest& p) {
  const auto replay = makeReplay(p);
  for (int id = 1; id <= 30; ++id) replay->add(transitionNumber(id));
  Rng rng(8);
  Batch batch;
  replay->sample(32, rng, batch);  // sizes the batch
  Eigen::VectorXd td = Eigen::VectorXd::Ones(32);
  const Transition t = transitionNumber(77);
  std::size_t allocations = 0;
  {
    const AllocationCount counter;
    for (int i = 0; i < 20; ++i) {
      replay->sample(32, rng, batch);
      replay->updatePriorities(batch.indices, td);
      replay->add(t);
    }
    allocations = counter.count();
  }
  QC_EXPECT(allocations == 0u,
            "sample()/updatePriorities()/add() allocated " << allocations << " times");
}

void rejectsUnknownParams(Context& ctx, const PluginUnderTest& p) {
  expectUnknownKeyRejected(ctx, replayParams(p), displayName(p.plugin),
                           [&](Params& params) { makeReplay(p, params); });
}

void rejectsWronglyTypedAndOutOfRangeParams(Context& ctx, const PluginUnderTest& p) {
  Params effective = replayParams(p);
  makeReplay(p, effective);
  expectWronglyTypedScalarsRejected(ctx, effective, [&](Params& params) { makeReplay(p, params); });
  if (effective.has("capacity")) {
    for (const char* bad : {"capacity=0", "capacity=-5", "capacity=2.5"}) {
      const Context::Trace trace(ctx, bad);
      Params params = reparsed(effective);
      params.applyOverride(bad);
      const std::string msg = configErrorOf(ctx, [&] { makeReplay(p, params); });
      QC_EXPECT(contains(msg, "capacity"), "the error does not name 'capacity': " << msg);
    }
  }
}

}  // namespace

std::vector<Check> replayChecks() {
  return {
      makeCheck("SizeAndCapacityContract",
                "size() grows to capacity() and stays; capacity() as configured",
                sizeAndCapacityContract),
      makeCheck("SampleFillsExactlyBatchSizeWithStoredTransitions",
                "batches of the asked size holding intact stored transitions",
                sampleFillsExactlyBatchSize),
      makeCheck("SampleCoversTheWholeBuffer",
                "every stored transition is sampled eventually (when the buffer declares "
                "samples_whole_buffer)",
                sampleCoversTheWholeBuffer),
      makeCheck("SameRngSeedGivesIdenticalBatches",
                "the same rng gives bit-identical batches; another rng other ones",
                sameRngSeedGivesIdenticalBatches),
      makeAllocationCheck("SampleDoesNotAllocateOnceTheBatchIsSized",
                          "no heap allocation in sample()/updatePriorities()/add() once sized",
                          sampleDoesNotAllocateOnceTheBatchIsSized),
      makeCheck("RejectsUnknownParams", "an unknown key is a ConfigError naming key and plugin",
                rejectsUnknownParams),
      makeCheck("RejectsWronglyTypedAndOutOfRangeParams",
                "strings for numbers and capacity 0, -5, 2.5 are ConfigErrors naming the key",
                rejectsWronglyTypedAndOutOfRangeParams),
  };
}

void preflightReplay(const PluginUnderTest& p) {
  makeReplay(p);
}

std::vector<InjectedParam> injectedReplayParams(const PluginUnderTest& p) {
  if (paramsOf(p).has("capacity")) return {};
  return {{"capacity=" + std::to_string(kDefaultReplayCapacity),
           "small, so that overwriting and coverage are exercised"}};
}

void configureReplayOn(const PluginUnderTest& p, Params& params) {
  makeReplay(p, params);
}

}  // namespace qplan::check::detail
