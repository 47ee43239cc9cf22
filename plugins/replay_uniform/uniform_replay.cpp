#include "uniform_replay.hpp"

#include <stdexcept>

#include "qplan/memory_budget.hpp"

namespace qplan::plugins {

void UniformReplay::configure(Params& params, int observation_dim) {
  const auto capacity = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 20000));
  requireMemory(
      params, "capacity",
      static_cast<double>(capacity) * replay::TransitionRing::bytesPerTransition(observation_dim),
      "a buffer of " + std::to_string(capacity) + " transitions of " +
          std::to_string(observation_dim) + " features");
  ring_.reset(capacity, observation_dim);
}

void UniformReplay::sample(int batch_size, Rng& rng, Batch& out) {
  if (ring_.size() == 0) throw std::logic_error("replay_uniform: sample() from an empty buffer");
  out.resize(ring_.observationDim(), batch_size);
  for (int k = 0; k < batch_size; ++k) {
    ring_.copyTo(rng.uniformIndex(ring_.size()), k, out);
    out.weights(k) = 1.0;
  }
}

void UniformReplay::saveCheckpoint(const std::string& path) const {
  StateWriter out("replay_uniform");
  ring_.saveState(out);
  out.write(path);
}

void UniformReplay::loadCheckpoint(const std::string& path) {
  ring_.loadState(StateReader(path, "replay_uniform"));
}

}  // namespace qplan::plugins
