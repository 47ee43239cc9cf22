#pragma once
// Fixed-capacity ring of transitions, column-wise, shared by the replay
// plugins: they differ only in which slots they sample and how they weight them.
#include <stdexcept>
#include <vector>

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
