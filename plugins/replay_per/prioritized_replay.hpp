#pragma once
// Proportional prioritised replay (Schaul et al. 2016; paper §4.3, eq. 10):
// P(i) = p_i^α / Σ p^α with p_i = min(|δ_i| + ε, clip); new samples enter at
// the current maximum priority; weights w_i = (N·P(i))^−β / max_j w_j with β
// annealed linearly from beta_start to 1 over training progress.
#include <cmath>
#include <vector>

#include "qplan/replay_buffer.hpp"
#include "sum_tree.hpp"
#include "transition_ring.hpp"

namespace qplan::plugins {

/// Importance weight of a sample with probability `p` , normalised by
/// the weight of the least likely sample (`p_min`).
inline double importanceWeight(double p, double p_min, double beta);

class PrioritizedReplay final : public ReplayBuffer {
 public:
  void configure(Params& params, int observation_dim) override;
  ReplaySpecs specs() const override { return {true}; }
  void add(const Transition& transition) override;
  void sample(int batch_size, Rng& rng, Batch& out) override;
  void updatePriorities(const std::vector<std::size_t>& indices,
                        const Eigen::Ref<const Eigen::VectorXd>& td_errors) override;
  std::size_t size() const override { return ring_.size(); }
  std::size_t capacity() const override { return ring_.capacity(); }
  void setProgress(double fraction) override;

  double probability(std::size_t slot) const { return tree_.get(slot) / tree_.total(); }
  double beta() const { return beta_; }

 private:
  double priorityOf(double td_error) const;

  double alpha_ = 0.6;
  double beta_start_ = 0.4;
  double beta_ = 0.4;
  double epsilon_ = 1e-3;
  double clip_ = 0.0;  // 0: no clip
  double max_priority_ = 1.0;
  TransitionRing ring_;
  SumTree<double> tree_;
};

inline double importanceWeight(double p, double p_min, double beta) {
  return std::pow(p / p_min, -beta);  // (N·p)^-β / (N·p_min)^-β
}

}  // namespace qplan::plugins
