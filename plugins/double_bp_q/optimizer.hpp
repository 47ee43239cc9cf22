#pragma once
// First-order optimisers over a flat parameter vector. State is sized at
// construction; step() does not allocate.
#include <Eigen/Core>

#include <string>

#include "qplan/state_file.hpp"

namespace qplan::plugins {

enum class OptimizerKind { Sgd, RmsProp, Adam };
OptimizerKind parseOptimizer(const std::string& name);  // throws std::invalid_argument
const char* toString(OptimizerKind k);

struct OptimizerConfig {
  OptimizerKind kind = OptimizerKind::Adam;
  double learning_rate = 0.001;
  double beta1 = 0.9;    // Adam first moment
  double beta2 = 0.999;  // Adam second moment; RMSProp's decay uses rms_decay
  double rms_decay = 0.99;
  double epsilon = 1e-8;
  double grad_clip_norm = 0.0;  // 0: no clipping
};

class Optimizer {
 public:
  Optimizer() = default;
  Optimizer(OptimizerConfig config, Eigen::Index parameter_count);
  /// params -= update(grad). `grad` may be modified (clipping).
  void step(Eigen::Ref<Eigen::VectorXd> params, Eigen::Ref<Eigen::VectorXd> grad);
  void reset();
  const OptimizerConfig& config() const { return config_; }

  /// The complete state (moments, step count) for checkpoints, under `prefix`.
  void saveState(StateWriter& out, const std::string& prefix) const;
  /// Throws FileFormatError (changing nothing) when the stored state does not fit.
  void loadState(const StateReader& in, const std::string& prefix);

 private:
  OptimizerConfig config_;
  Eigen::VectorXd m_;
  Eigen::VectorXd v_;
  long steps_ = 0;
};

}  // namespace qplan::plugins
