#pragma once
#include <vector>

#include "qplan/replay/transition_ring.hpp"
#include "qplan/replay_buffer.hpp"

namespace qplan::plugins {

/// Ring buffer with uniform sampling (with replacement); weights are all 1.
class UniformReplay final : public ReplayBuffer {
 public:
  void configure(Params& params, int observation_dim) override;
  ReplaySpecs specs() const override {
    ReplaySpecs s;
    s.prioritised = false;
    s.resumable = true;
    s.samples_whole_buffer = true;
    return s;
  }
  void add(const Transition& transition) override { ring_.add(transition); }
  void sample(int batch_size, Rng& rng, Batch& out) override;
  void updatePriorities(const std::vector<std::size_t>&,
                        const Eigen::Ref<const Eigen::VectorXd>&) override {}
  std::size_t size() const override { return ring_.size(); }
  std::size_t capacity() const override { return ring_.capacity(); }
  /// The stored transitions and the ring position.
  void saveCheckpoint(const std::string& path) const override;
  void loadCheckpoint(const std::string& path) override;

 private:
  replay::TransitionRing ring_;
};

}  // namespace qplan::plugins
