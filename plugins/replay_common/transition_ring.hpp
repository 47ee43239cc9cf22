#pragma once
// Fixed-capacity ring of transitions, column-wise, shared by the replay
// plugins: they differ only in which slots they sample and how they weight them.
#include <stdexcept>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/state_file.hpp"
#include "qplan/types.hpp"

namespace qplan::plugins {

class TransitionRing {
 public:
  /// Bytes reset() allocates per transition of `observation_dim` values.
  static double bytesPerTransition(int observation_dim) {
    return 2.0 * sizeof(double) * observation_dim + sizeof(int) + 2.0 * sizeof(double) +
           sizeof(ActionMask);
  }
  void reset(std::size_t capacity, int observation_dim) {
    if (capacity == 0) throw std::invalid_argument("replay: capacity must be positive");
    if (observation_dim <= 0) throw std::invalid_argument("replay: observation_dim <= 0");
    capacity_ = capacity;
    const auto cap = static_cast<Eigen::Index>(capacity);
    observations_.setZero(observation_dim, cap);
    next_observations_.setZero(observation_dim, cap);
    actions_.setZero(cap);
    rewards_.setZero(cap);
    terminated_.setZero(cap);
    next_masks_.assign(capacity, ActionMask());
    size_ = next_ = 0;
  }

  /// Stores a copy, overwriting the oldest once full; returns the slot written.
  std::size_t add(const Transition& t) {
    if (t.observation.size() != observations_.rows() ||
        t.next_observation.size() != observations_.rows())
      throw std::invalid_argument("replay: observation size does not match configure()");
    const std::size_t slot = next_;
    const auto i = static_cast<Eigen::Index>(slot);
    observations_.col(i) = t.observation;
    next_observations_.col(i) = t.next_observation;
    actions_(i) = t.action;
    rewards_(i) = t.reward;
    terminated_(i) = t.terminated ? 1.0 : 0.0;
    next_masks_[slot] = t.next_mask;
    next_ = (next_ + 1) % capacity_;
    if (size_ < capacity_) ++size_;
    return slot;
  }

  /// Copies slot `slot` into column `k` of `out` (weights untouched).
  void copyTo(std::size_t slot, int k, Batch& out) const {
    const auto i = static_cast<Eigen::Index>(slot);
    out.observations.col(k) = observations_.col(i);
    out.next_observations.col(k) = next_observations_.col(i);
    out.actions(k) = actions_(i);
    out.rewards(k) = rewards_(i);
    out.terminated(k) = terminated_(i);
    out.next_masks[static_cast<std::size_t>(k)] = next_masks_[slot];
    out.indices[static_cast<std::size_t>(k)] = slot;
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  int observationDim() const { return static_cast<int>(observations_.rows()); }
  /// The slot the next add() writes.
  std::size_t nextSlot() const { return next_; }

  /// The stored transitions and ring position, for checkpoints. Only the
  /// first size() slots are written; the others hold nothing add() reads.
  void saveState(StateWriter& out) const {
    const auto n = static_cast<Eigen::Index>(size_);
    const auto rows = observations_.rows();
    out.putUint("ring.capacity", capacity_);
    out.putUint("ring.size", size_);
    out.putUint("ring.next", next_);
    out.putArray("ring.observations", observations_.data(), static_cast<std::size_t>(rows * n));
    out.putArray("ring.next_observations", next_observations_.data(),
                 static_cast<std::size_t>(rows * n));
    std::vector<double> column(size_);
    for (std::size_t i = 0; i < size_; ++i) column[i] = actions_(static_cast<Eigen::Index>(i));
    out.putArray("ring.actions", column.data(), size_);
    out.putArray("ring.rewards", rewards_.data(), size_);
    out.putArray("ring.terminated", terminated_.data(), size_);
    for (std::size_t i = 0; i < size_; ++i) column[i] = next_masks_[i].size();
    out.putArray("ring.mask_sizes", column.data(), size_);
    for (std::size_t i = 0; i < size_; ++i)
      column[i] = static_cast<double>(next_masks_[i].bits() & 0xFFFFFFFFULL);
    out.putArray("ring.mask_low", column.data(), size_);
    for (std::size_t i = 0; i < size_; ++i)
      column[i] = static_cast<double>(next_masks_[i].bits() >> 32);
    out.putArray("ring.mask_high", column.data(), size_);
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
    const auto rows = static_cast<std::size_t>(observations_.rows());
    const auto obs = in.getArray("ring.observations", rows * size);
    const auto next_obs = in.getArray("ring.next_observations", rows * size);
    const auto actions = in.getArray("ring.actions", size);
    const auto rewards = in.getArray("ring.rewards", size);
    const auto terminated = in.getArray("ring.terminated", size);
    const auto mask_sizes = in.getArray("ring.mask_sizes", size);
    const auto low = in.getArray("ring.mask_low", size);
    const auto high = in.getArray("ring.mask_high", size);
    for (std::size_t i = 0; i < size; ++i)
      if (!(mask_sizes[i] >= 0 && mask_sizes[i] <= ActionMask::kMaxActions && low[i] >= 0 &&
            low[i] <= 4294967295.0 && high[i] >= 0 && high[i] <= 4294967295.0))
        throw FileFormatError(in.path() + ": checkpoint replay ring: bad action mask in slot " +
                              std::to_string(i));
    // Everything read and checked: only now change state.
    const auto n = static_cast<Eigen::Index>(size);
    const auto r = static_cast<Eigen::Index>(rows);
    observations_.leftCols(n) = Eigen::Map<const Eigen::MatrixXd>(obs.data(), r, n);
    next_observations_.leftCols(n) = Eigen::Map<const Eigen::MatrixXd>(next_obs.data(), r, n);
    for (std::size_t i = 0; i < size; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      actions_(k) = static_cast<int>(actions[i]);
      rewards_(k) = rewards[i];
      terminated_(k) = terminated[i];
      const auto bits =
          static_cast<std::uint64_t>(low[i]) | (static_cast<std::uint64_t>(high[i]) << 32);
      next_masks_[i] = ActionMask::fromBits(static_cast<int>(mask_sizes[i]), bits);
    }
    size_ = size;
    next_ = next;
  }

 private:
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  Eigen::MatrixXd observations_;
  Eigen::MatrixXd next_observations_;
  Eigen::VectorXi actions_;
  Eigen::VectorXd rewards_;
  Eigen::VectorXd terminated_;
  std::vector<ActionMask> next_masks_;
};

}  // namespace qplan::plugins
