#pragma once
#include <memory>

#include "qplan/exploration.hpp"
#include "qplan/nn/mlp.hpp"
#include "qplan/nn/optimizer.hpp"
#include "qplan/policy.hpp"

namespace qplan::plugins {

using nn::Activation;
using nn::BasicMlp;
using nn::BasicOptimizer;
using nn::denseKernelIsa;
using nn::Mlp;
using nn::MlpF32;
using nn::OptimizerConfig;
using nn::OptimizerKind;
using nn::parseActivation;
using nn::parseOptimizer;

enum class Precision { Float64, Float32 };

/// The networks, optimiser and scratch of DoubleBpQ in one precision T.
template <class T>
struct DoubleBpQNetworks {
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

  BasicMlp<T> eval;
  BasicMlp<T> target;
  BasicOptimizer<T> optimizer;
  Vector anchor;  // the parent's weights; empty when not pulling

  typename BasicMlp<T>::Workspace act_ws;
  typename BasicMlp<T>::Workspace eval_next_ws;
  typename BasicMlp<T>::Workspace target_next_ws;
  typename BasicMlp<T>::Workspace eval_ws;
  Vector targets;
  Matrix q_eval_next;
  Matrix q_target_next;
  Matrix q_eval;
  Vector q_single;
  Vector grad;
};

/// The paper's Double BP Q learner: eval and target MLPs, Double-DQN target
/// with masked argmax, importance-weighted squared TD loss, target copy every
/// target_update_period learning calls (the paper's replace_size), dynamic
/// epsilon (the greedy_probability schedule).
///
/// `precision: float32|float64` (default float64) selects the arithmetic of
/// the networks, the optimiser and the loss; weights files and checkpoints
/// store double either way (float32 values convert exactly; a float64 file
/// loaded at float32 is rounded to nearest).
class DoubleBpQ final : public Policy, public Learner {
 public:
  DoubleBpQ();
  ~DoubleBpQ() override;
  void configure(Params& params, const PolicyContext& context) override;
  /// Masks, needs weights; the dense kernels' instruction set (denseKernelIsa).
  PolicySpecs specs() const override {
    PolicySpecs s;
    s.kernel_instruction_set = denseKernelIsa();
    return s;
  }
  LearnerSpecs learnerSpecs() const override {
    LearnerSpecs s;
    s.uses_replay = true;
    s.uses_importance_weights = true;
    s.random_initialisation = true;
    s.resumable = true;
    return s;
  }
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          ActMode mode, Rng& rng) override;
  LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) override;
  /// {"exploitation_rate", the greedy probability of Explore mode now}.
  void progress(std::vector<ProgressValue>& out) const override {
    out.push_back({"exploitation_rate", exploitationRate()});
  }
  /// The probability of the greedy action in Explore mode (the schedule at
  /// the current learn call).
  double exploitationRate() const { return schedule_.at(learn_calls_); }
  /// Learning calls so far (drive the schedule and the target copies).
  std::int64_t learnCalls() const { return learn_calls_; }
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
  Precision precision() const { return f32_ ? Precision::Float32 : Precision::Float64; }
  /// The float64 networks; throws std::logic_error at precision float32.
  const Mlp& evalNetwork() const;
  const Mlp& targetNetwork() const;
  /// Parameters in double, in either precision.
  Eigen::VectorXd evalParameters() const;
  Eigen::VectorXd targetParameters() const;

 private:
  template <class T>
  void setUp(std::unique_ptr<DoubleBpQNetworks<T>>& nets, const std::vector<int>& sizes,
             Activation activation, const OptimizerConfig& opt, std::uint64_t seed);
  template <class T>
  void reserve(DoubleBpQNetworks<T>& nets, int batch);
  template <class T>
  int actWith(DoubleBpQNetworks<T>& nets, const Eigen::Ref<const Eigen::VectorXd>& observation,
              const ActionMask& mask);
  template <class T>
  LearnResult learnWith(DoubleBpQNetworks<T>& nets, const Batch& batch,
                        Eigen::Ref<Eigen::VectorXd> td_errors);
  /// Calls f(nets) on the networks of the configured precision.
  template <class F>
  decltype(auto) visit(F&& f) const {
    return f32_ ? f(*f32_) : f(*f64_);
  }
  template <class F>
  decltype(auto) visit(F&& f) {
    return f32_ ? f(*f32_) : f(*f64_);
  }
  std::string architecture() const;
  const std::vector<int>& sizes() const;
  Activation activation() const;
  std::size_t parameterCount() const;
  /// Q values (actions x n) from the network's raw outputs (outputs x ld
  /// panel): identity, or for the dueling head (Wang et al. 2016, not in the
  /// paper) V + A - mean(A).
  template <class Raw, class Q>
  void toQ(const Raw& raw, int n, Q& q) const;

  std::unique_ptr<DoubleBpQNetworks<double>> f64_;
  std::unique_ptr<DoubleBpQNetworks<float>> f32_;
  ExploitationSchedule schedule_;
  double gamma_ = 0.95;
  int target_update_period_ = 20;  // learning calls between target copies
  int actions_ = 3;
  bool dueling_ = false;
  std::int64_t learn_calls_ = 0;
  double transfer_l2_ = 0.0;  // λ of the pull toward the transferred weights
};

}  // namespace qplan::plugins
