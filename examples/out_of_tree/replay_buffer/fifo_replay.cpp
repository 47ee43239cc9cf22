#include "fifo_replay.hpp"

#include <stdexcept>
#include <utility>

namespace replay_fifo {

void FifoReplay::configure(qplan::Params& params, int observation_dim) {
  if (observation_dim <= 0) throw std::invalid_argument("replay_fifo: observation_dim <= 0");
  capacity_ = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 10000));
  without_replacement_ = params.getBool("without_replacement", true);
  const auto cap = static_cast<Eigen::Index>(capacity_);
  observations_.setZero(observation_dim, cap);
  next_observations_.setZero(observation_dim, cap);
  actions_.setZero(cap);
  rewards_.setZero(cap);
  terminated_.setZero(cap);
  next_masks_.assign(capacity_, qplan::ActionMask());
  permutation_.clear();
  permutation_.reserve(capacity_);
  size_ = next_ = 0;
}

void FifoReplay::add(const qplan::Transition& t) {
  if (capacity_ == 0) throw std::logic_error("replay_fifo: add() before configure()");
  if (t.observation.size() != observations_.rows() ||
      t.next_observation.size() != observations_.rows())
    throw std::invalid_argument("replay_fifo: observation size does not match configure()");
  const auto i = static_cast<Eigen::Index>(next_);
  observations_.col(i) = t.observation;
  next_observations_.col(i) = t.next_observation;
  actions_(i) = t.action;
  rewards_(i) = t.reward;
  terminated_(i) = t.terminated ? 1.0 : 0.0;
  next_masks_[next_] = t.next_mask;
  if (size_ < capacity_) {
    permutation_.push_back(size_);  // within the reserved capacity: no allocation
    ++size_;
  }
  next_ = (next_ + 1) % capacity_;
}

void FifoReplay::copySlot(std::size_t slot, int column, qplan::Batch& out) const {
  const auto i = static_cast<Eigen::Index>(slot);
  out.observations.col(column) = observations_.col(i);
  out.next_observations.col(column) = next_observations_.col(i);
  out.actions(column) = actions_(i);
  out.rewards(column) = rewards_(i);
  out.terminated(column) = terminated_(i);
  out.next_masks[static_cast<std::size_t>(column)] = next_masks_[slot];
  out.indices[static_cast<std::size_t>(column)] = slot;
  out.weights(column) = 1.0;
}

void FifoReplay::sample(int batch_size, qplan::Rng& rng, qplan::Batch& out) {
  if (size_ == 0) throw std::logic_error("replay_fifo: sample() from an empty buffer");
  if (batch_size <= 0) throw std::invalid_argument("replay_fifo: batch_size must be positive");
  out.resize(static_cast<int>(observations_.rows()), batch_size);
  const auto batch = static_cast<std::size_t>(batch_size);
  if (without_replacement_ && batch <= size_) {
    // Partial Fisher-Yates: the first batch_size entries become a uniform
    // sample without replacement; the rest stays a permutation.
    for (std::size_t k = 0; k < batch; ++k) {
      const std::size_t j = k + rng.uniformIndex(size_ - k);
      std::swap(permutation_[k], permutation_[j]);
      copySlot(permutation_[k], static_cast<int>(k), out);
    }
  } else {
    for (std::size_t k = 0; k < batch; ++k)
      copySlot(rng.uniformIndex(size_), static_cast<int>(k), out);
  }
}

}  // namespace replay_fifo
