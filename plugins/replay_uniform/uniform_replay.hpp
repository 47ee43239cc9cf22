#pragma once
#include <vector>

#include "qplan/replay_buffer.hpp"

namespace qplan::plugins {

/// Ring buffer with uniform sampling (with replacement); weights are all 1.
class UniformReplay final : public ReplayBuffer {
 public:
  void configure(Params& params, int observation_dim) override;
  ReplaySpecs specs() const override { return {false}; }
  void add(const Transition& transition) override;
  void sample(int batch_size, Rng& rng, Batch& out) override;
  void updatePriorities(const std::vector<std::size_t>&,
                        const Eigen::Ref<const Eigen::VectorXd>&) override {}
  std::size_t size() const override { return size_; }
  std::size_t capacity() const override { return capacity_; }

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
