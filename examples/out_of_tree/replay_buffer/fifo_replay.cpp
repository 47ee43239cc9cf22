#include "fifo_replay.hpp"

#include <stdexcept>
#include <utility>

namespace replay_fifo {

void FifoReplay::configure(qplan::Params& params, int observation_dim) {
  if (observation_dim <= 0) throw std::invalid_argument("replay_fifo: observation_dim <= 0");
  const auto capacity = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 10000));
  without_replacement_ = params.getBool("without_replacement", true);
  ring_.reset(capacity, observation_dim);
  permutation_.clear();
  permutation_.reserve(capacity);
}

void FifoReplay::add(const qplan::Transition& t) {
  if (ring_.capacity() == 0) throw std::logic_error("replay_fifo: add() before configure()");
  const std::size_t size_before = ring_.size();
  ring_.add(t);  // checks the observation sizes
  if (ring_.size() > size_before)
    permutation_.push_back(size_before);  // within the reserved capacity: no allocation
}

void FifoReplay::copySlot(std::size_t slot, int column, qplan::Batch& out) const {
  ring_.copyTo(slot, column, out);
  out.weights(column) = 1.0;
}

void FifoReplay::sample(int batch_size, qplan::Rng& rng, qplan::Batch& out) {
  const std::size_t size = ring_.size();
  if (size == 0) throw std::logic_error("replay_fifo: sample() from an empty buffer");
  if (batch_size <= 0) throw std::invalid_argument("replay_fifo: batch_size must be positive");
  out.resize(ring_.observationDim(), batch_size);
  const auto batch = static_cast<std::size_t>(batch_size);
  if (without_replacement_ && batch <= size) {
    // Partial Fisher-Yates: the first batch_size entries become a uniform
    // sample without replacement; the rest stays a permutation.
    for (std::size_t k = 0; k < batch; ++k) {
      const std::size_t j = k + rng.uniformIndex(size - k);
      std::swap(permutation_[k], permutation_[j]);
      copySlot(permutation_[k], static_cast<int>(k), out);
    }
  } else {
    for (std::size_t k = 0; k < batch; ++k)
      copySlot(rng.uniformIndex(size), static_cast<int>(k), out);
  }
}

}  // namespace replay_fifo
