#pragma once
// Fixed-capacity ring of transitions for replay-buffer plugins (qplan::replay,
// docs/plugins.md "Libraries for plugins"): replay_uniform and replay_per
// store in it and differ only in which slots they sample and how they weight
// them. Each transition is one record of consecutive doubles starting on a
// cache line, so that a random draw reads as few lines as possible. A mask's
// actions 0..63 are in the record; the ring allocates a side array for the
// rest (24 bytes per transition) at the first mask of more than 64 actions,
// so that the grid worlds' records keep their size.
// Header-only: it is compiled into each plugin and crosses no plugin boundary.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/replay/cache_line_allocator.hpp"
#include "qplan/state_file.hpp"
#include "qplan/types.hpp"

namespace qplan::replay {

class TransitionRing {
 public:
  /// Bytes reset() allocates per transition of `observation_dim` values (a
  /// mask of more than 64 actions adds 24 more, allocated at the first one).
  static double bytesPerTransition(int observation_dim) {
    return sizeof(double) * static_cast<double>(strideFor(observation_dim));
  }
  void reset(std::size_t capacity, int observation_dim) {
    if (capacity == 0) throw std::invalid_argument("replay: capacity must be positive");
    if (observation_dim <= 0) throw std::invalid_argument("replay: observation_dim <= 0");
    capacity_ = capacity;
    dim_ = static_cast<std::size_t>(observation_dim);
    stride_ = strideFor(observation_dim);
    storage_.assign(capacity * stride_, 0.0);
    wide_.clear();
    wide_.shrink_to_fit();
    size_ = next_ = 0;  // all zeros: every record holds ActionMask() too
  }

  /// Stores a copy, overwriting the oldest once full; returns the slot written.
  std::size_t add(const Transition& t) {
    if (t.observation.size() != static_cast<Eigen::Index>(dim_) ||
        t.next_observation.size() != static_cast<Eigen::Index>(dim_))
      throw std::invalid_argument("replay: observation size does not match configure()");
    const std::size_t slot = next_;
    double* r = record(slot);
    for (std::size_t d = 0; d < dim_; ++d) {
      r[d] = t.observation(static_cast<Eigen::Index>(d));
      r[dim_ + d] = t.next_observation(static_cast<Eigen::Index>(d));
    }
    r[2 * dim_ + kAction] = t.action;
    r[2 * dim_ + kReward] = t.reward;
    r[2 * dim_ + kTerminated] = t.terminated ? 1.0 : 0.0;
    setMask(slot, t.next_mask);
    next_ = (next_ + 1) % capacity_;
    if (size_ < capacity_) ++size_;
    return slot;
  }

  /// Copies slot `slot` into column `k` of `out` (weights untouched).
  void copyTo(std::size_t slot, int k, Batch& out) const {
    const double* r = record(slot);
    double* obs = out.observations.data() + static_cast<std::size_t>(k) * dim_;
    double* next_obs = out.next_observations.data() + static_cast<std::size_t>(k) * dim_;
    for (std::size_t d = 0; d < dim_; ++d) {
      obs[d] = r[d];
      next_obs[d] = r[dim_ + d];
    }
    out.actions(k) = static_cast<int>(r[2 * dim_ + kAction]);
    out.rewards(k) = r[2 * dim_ + kReward];
    out.terminated(k) = r[2 * dim_ + kTerminated];
    out.next_masks[static_cast<std::size_t>(k)] = mask(slot);
    out.indices[static_cast<std::size_t>(k)] = slot;
  }

  /// Hints the cache to load slot `slot`'s record, for a copyTo() soon after.
  void prefetch(std::size_t slot) const {
    const double* r = record(slot);
    for (std::size_t line = 0; line < stride_; line += kLine) __builtin_prefetch(r + line);
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  int observationDim() const { return static_cast<int>(dim_); }
  /// The slot the next add() writes.
  std::size_t nextSlot() const { return next_; }

  /// The stored transitions and ring position, for checkpoints. Only the
  /// first size() slots are written; the others hold nothing add() reads.
  /// The format is column-wise, independent of the in-memory layout.
  void saveState(StateWriter& out) const {
    out.putUint("ring.capacity", capacity_);
    out.putUint("ring.size", size_);
    out.putUint("ring.next", next_);
    std::vector<double> obs(dim_ * size_), next_obs(dim_ * size_);
    for (std::size_t i = 0; i < size_; ++i)
      for (std::size_t d = 0; d < dim_; ++d) {
        obs[i * dim_ + d] = record(i)[d];
        next_obs[i * dim_ + d] = record(i)[dim_ + d];
      }
    out.putArray("ring.observations", obs.data(), obs.size());
    out.putArray("ring.next_observations", next_obs.data(), next_obs.size());
    std::vector<double> column(size_);
    const auto put_field = [&](const char* key, std::size_t field) {
      for (std::size_t i = 0; i < size_; ++i) column[i] = record(i)[2 * dim_ + field];
      out.putArray(key, column.data(), size_);
    };
    put_field("ring.actions", kAction);
    put_field("ring.rewards", kReward);
    put_field("ring.terminated", kTerminated);
    for (std::size_t i = 0; i < size_; ++i) column[i] = mask(i).size();
    out.putArray("ring.mask_sizes", column.data(), size_);
    for (std::size_t i = 0; i < size_; ++i) column[i] = lowHalf(mask(i).word(0));
    out.putArray("ring.mask_low", column.data(), size_);
    for (std::size_t i = 0; i < size_; ++i) column[i] = highHalf(mask(i).word(0));
    out.putArray("ring.mask_high", column.data(), size_);
    // Actions 64 and up, only when some mask has them (a ring of narrow masks
    // writes the format it always did): words 1.. of each slot, as 32-bit halves.
    if (!wide_.empty()) {
      std::vector<double> halves(size_ * kWideWords * 2);
      for (std::size_t i = 0; i < size_; ++i)
        for (std::size_t w = 0; w < kWideWords; ++w) {
          const std::uint64_t bits = wide_[i * kWideWords + w];
          halves[(i * kWideWords + w) * 2] = lowHalf(bits);
          halves[(i * kWideWords + w) * 2 + 1] = highHalf(bits);
        }
      out.putUint("ring.mask_words", ActionMask::kWords);
      out.putArray("ring.mask_wide", halves.data(), halves.size());
    }
  }

  /// Restores saveState()'s ring into one reset() with the same capacity and
  /// observation size. Throws FileFormatError naming the file, changing nothing.
  void loadState(const StateReader& in) {
    const std::uint64_t capacity = in.getUint("ring.capacity");
    const std::uint64_t size = in.getUint("ring.size");
    const std::uint64_t next = in.getUint("ring.next");
    if (capacity != capacity_ || size > capacity_ || next >= capacity_ ||
        (size < capacity_ && next != size))
      throw FileFormatError(in.path() + ": checkpoint replay ring (capacity " +
                            std::to_string(capacity) + ", size " + std::to_string(size) +
                            ", next " + std::to_string(next) + ") does not fit this buffer " +
                            "(capacity " + std::to_string(capacity_) + ")");
    const auto obs = in.getArray("ring.observations", dim_ * size);
    const auto next_obs = in.getArray("ring.next_observations", dim_ * size);
    const auto actions = in.getArray("ring.actions", size);
    const auto rewards = in.getArray("ring.rewards", size);
    const auto terminated = in.getArray("ring.terminated", size);
    const auto mask_sizes = in.getArray("ring.mask_sizes", size);
    const auto low = in.getArray("ring.mask_low", size);
    const auto high = in.getArray("ring.mask_high", size);
    const auto is_half = [](double v) { return v >= 0 && v <= 4294967295.0 && v == std::floor(v); };
    bool any_wide = false;
    for (std::size_t i = 0; i < size; ++i) {
      if (!(mask_sizes[i] >= 0 && mask_sizes[i] <= ActionMask::kMaxActions &&
            mask_sizes[i] == std::floor(mask_sizes[i]) && is_half(low[i]) && is_half(high[i])))
        throw FileFormatError(in.path() + ": checkpoint replay ring: bad action mask in slot " +
                              std::to_string(i));
      any_wide = any_wide || mask_sizes[i] > 64;
    }
    std::vector<double> halves;
    if (any_wide) {
      const std::uint64_t words = in.getUint("ring.mask_words");
      if (words != ActionMask::kWords)
        throw FileFormatError(in.path() + ": checkpoint replay ring: masks of " +
                              std::to_string(words) + " words, this build's hold " +
                              std::to_string(ActionMask::kWords));
      halves = in.getArray("ring.mask_wide", size * kWideWords * 2);
      for (std::size_t j = 0; j < halves.size(); ++j)
        if (!is_half(halves[j]))
          throw FileFormatError(in.path() + ": checkpoint replay ring: bad action mask in slot " +
                                std::to_string(j / (kWideWords * 2)));
    }
    if (any_wide && wide_.empty()) wide_.assign(capacity_ * kWideWords, 0);  // may throw: before
    // Everything read and checked: only now change state.
    for (std::size_t i = 0; i < size; ++i) {
      double* r = record(i);
      for (std::size_t d = 0; d < dim_; ++d) {
        r[d] = obs[i * dim_ + d];
        r[dim_ + d] = next_obs[i * dim_ + d];
      }
      r[2 * dim_ + kAction] = static_cast<int>(actions[i]);
      r[2 * dim_ + kReward] = rewards[i];
      r[2 * dim_ + kTerminated] = terminated[i];
      ActionMask::Words words{};
      words[0] = joinHalves(low[i], high[i]);
      if (any_wide)
        for (std::size_t w = 0; w < kWideWords; ++w)
          words[w + 1] =
              joinHalves(halves[(i * kWideWords + w) * 2], halves[(i * kWideWords + w) * 2 + 1]);
      setMask(i, ActionMask::fromWords(static_cast<int>(mask_sizes[i]), words));
    }
    size_ = size;
    next_ = next;
  }

 private:
  // A record: observation, next observation, then these fields (doubles),
  // the mask's bits stored bit for bit in one double.
  static constexpr std::size_t kAction = 0, kReward = 1, kTerminated = 2, kMaskSize = 3,
                               kMaskBits = 4, kFields = 5;
  static constexpr std::size_t kLine = kCacheLineBytes / sizeof(double);
  /// Mask words beyond the first, in the side array wide_.
  static constexpr std::size_t kWideWords = ActionMask::kWords - 1;
  /// A mask word in a state file: two exact doubles of 32 bits each.
  static double lowHalf(std::uint64_t bits) { return static_cast<double>(bits & 0xFFFFFFFFULL); }
  static double highHalf(std::uint64_t bits) { return static_cast<double>(bits >> 32); }
  static std::uint64_t joinHalves(double low, double high) {
    return static_cast<std::uint64_t>(low) | (static_cast<std::uint64_t>(high) << 32);
  }
  /// Doubles per record: whole cache lines, so one record spans as few as
  /// it can (2 lines for 5 features, where the columns took 6).
  static std::size_t strideFor(int observation_dim) {
    const std::size_t values = 2 * static_cast<std::size_t>(observation_dim) + kFields;
    return (values + kLine - 1) / kLine * kLine;
  }

  double* record(std::size_t slot) { return storage_.data() + slot * stride_; }
  const double* record(std::size_t slot) const { return storage_.data() + slot * stride_; }
  ActionMask mask(std::size_t slot) const {
    const double* r = record(slot);
    ActionMask::Words words{};
    std::memcpy(&words[0], &r[2 * dim_ + kMaskBits], sizeof words[0]);
    if (!wide_.empty())
      for (std::size_t w = 0; w < kWideWords; ++w) words[w + 1] = wide_[slot * kWideWords + w];
    return ActionMask::fromWords(static_cast<int>(r[2 * dim_ + kMaskSize]), words);
  }
  void setMask(std::size_t slot, const ActionMask& m) {
    double* r = record(slot);
    r[2 * dim_ + kMaskSize] = m.size();
    const std::uint64_t low = m.word(0);
    std::memcpy(&r[2 * dim_ + kMaskBits], &low, sizeof low);
    if (m.size() > 64 && wide_.empty()) wide_.assign(capacity_ * kWideWords, 0);
    if (!wide_.empty())
      for (std::size_t w = 0; w < kWideWords; ++w)
        wide_[slot * kWideWords + w] = m.word(static_cast<int>(w + 1));
  }

  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::size_t dim_ = 0;
  std::size_t stride_ = 0;
  std::vector<double, CacheLineAllocator<double>> storage_;  // records, stride_ apart
  std::vector<std::uint64_t> wide_;  // kWideWords per slot once a mask exceeds 64 actions
};

}  // namespace qplan::replay
