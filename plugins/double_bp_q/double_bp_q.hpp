#pragma once
#include "mlp.hpp"
#include "optimizer.hpp"
#include "qplan/exploration.hpp"
#include "qplan/policy.hpp"

namespace qplan::plugins {

/// The paper's Double BP Q learner: eval and target MLPs, Double-DQN target
/// with masked argmax, importance-weighted squared TD loss, target copy every
/// target_update_period learning calls (the paper's replace_size), dynamic
/// epsilon (the greedy_probability schedule).
class DoubleBpQ final : public Policy {
 public:
  void configure(Params& params, const PolicyContext& context) override;
  PolicySpecs specs() const override { return {true, true, true, true, true, true}; }
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          ActMode mode, Rng& rng) override;
  LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) override;
  double exploitationRate() const override { return schedule_.at(learn_calls_); }
  std::int64_t learnCalls() const override { return learn_calls_; }
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  void transferFrom(const std::string& path) override;
  /// Both networks, the optimiser's moments and step count, the learn-call
  /// counter (ε schedule, target copies) and the transfer anchor
  /// (checkpoint.cpp).
  void saveCheckpoint(const std::string& path) const override;
  void loadCheckpoint(const std::string& path) override;

  /// Greedy Q values of one observation (for tests and tools).
  Eigen::VectorXd qValues(const Eigen::Ref<const Eigen::VectorXd>& observation);
  const Mlp& evalNetwork() const { return eval_; }
  const Mlp& targetNetwork() const { return target_; }

 private:
  void reserve(int batch);
  std::string architecture() const;
  /// Q values (actions x n) from the network's raw outputs: identity, or for
  /// the dueling head (Wang et al. 2016, not in the paper) V + A - mean(A).
  void toQ(const Eigen::Ref<const Eigen::MatrixXd>& raw, int n,
           Eigen::Ref<Eigen::MatrixXd> q) const;

  Mlp eval_;
  Mlp target_;
  Optimizer optimizer_;
  ExploitationSchedule schedule_;
  double gamma_ = 0.95;
  int target_update_period_ = 20;  // learning calls between target copies
  int actions_ = 3;
  bool dueling_ = false;
  std::int64_t learn_calls_ = 0;
  double transfer_l2_ = 0.0;  // λ of the pull toward the transferred weights
  Eigen::VectorXd anchor_;    // the parent's weights; empty when not pulling

  Mlp::Workspace act_ws_;
  Mlp::Workspace eval_next_ws_;
  Mlp::Workspace target_next_ws_;
  Mlp::Workspace eval_ws_;
  Eigen::VectorXd targets_;
  Eigen::MatrixXd q_eval_next_;
  Eigen::MatrixXd q_target_next_;
  Eigen::MatrixXd q_eval_;
  Eigen::MatrixXd q_grad_;
  Eigen::VectorXd q_grad_sums_;
  Eigen::VectorXd q_single_;
  Eigen::MatrixXd output_grad_;
  Eigen::VectorXd grad_;
};

}  // namespace qplan::plugins
