#include "uniform_replay.hpp"

#include <stdexcept>

namespace qplan::plugins {

void UniformReplay::configure(Params& params, int observation_dim) {
  if (observation_dim <= 0) throw std::invalid_argument("replay_uniform: observation_dim <= 0");
  capacity_ = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 20000));
  const auto cap = static_cast<Eigen::Index>(capacity_);
  observations_.setZero(observation_dim, cap);
  next_observations_.setZero(observation_dim, cap);
  actions_.setZero(cap);
  rewards_.setZero(cap);
  terminated_.setZero(cap);
  next_masks_.assign(capacity_, ActionMask());
  size_ = next_ = 0;
}

void UniformReplay::add(const Transition& t) {
  if (t.observation.size() != observations_.rows() ||
      t.next_observation.size() != observations_.rows())
    throw std::invalid_argument("replay_uniform: observation size does not match configure()");
  const auto i = static_cast<Eigen::Index>(next_);
  observations_.col(i) = t.observation;
  next_observations_.col(i) = t.next_observation;
  actions_(i) = t.action;
  rewards_(i) = t.reward;
  terminated_(i) = t.terminated ? 1.0 : 0.0;
  next_masks_[next_] = t.next_mask;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void UniformReplay::sample(int batch_size, Rng& rng, Batch& out) {
  if (size_ == 0) throw std::logic_error("replay_uniform: sample() from an empty buffer");
  out.resize(static_cast<int>(observations_.rows()), batch_size);
  for (int k = 0; k < batch_size; ++k) {
    const std::size_t slot = rng.uniformIndex(size_);
    const auto i = static_cast<Eigen::Index>(slot);
    out.observations.col(k) = observations_.col(i);
    out.next_observations.col(k) = next_observations_.col(i);
    out.actions(k) = actions_(i);
    out.rewards(k) = rewards_(i);
    out.terminated(k) = terminated_(i);
    out.next_masks[static_cast<std::size_t>(k)] = next_masks_[slot];
    out.weights(k) = 1.0;
    out.indices[static_cast<std::size_t>(k)] = slot;
  }
}

}  // namespace qplan::plugins
