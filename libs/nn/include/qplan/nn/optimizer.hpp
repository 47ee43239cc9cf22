#pragma once
// First-order optimisers over a flat parameter vector, in float64 (Optimizer)
// or float32 (OptimizerF32). State is sized at construction; step() does not
// allocate. Checkpoints store the state as double (exact for both).
#include <Eigen/Core>

#include <string>

#include "qplan/state_file.hpp"

namespace qplan::nn {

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

template <class T>
class BasicOptimizer {
 public:
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  BasicOptimizer() = default;
  BasicOptimizer(OptimizerConfig config, Eigen::Index parameter_count);
  /// params -= update(grad). `grad` may be modified (clipping).
  void step(Eigen::Ref<Vector> params, Eigen::Ref<Vector> grad);
  void reset();
  const OptimizerConfig& config() const { return config_; }

  /// The complete state (moments, step count) for checkpoints, under `prefix`.
  void saveState(StateWriter& out, const std::string& prefix) const;
  /// Throws FileFormatError (changing nothing) when the stored state does not fit.
  void loadState(const StateReader& in, const std::string& prefix);

 private:
  OptimizerConfig config_;
  Vector m_;
  Vector v_;
  long steps_ = 0;
};

using Optimizer = BasicOptimizer<double>;
using OptimizerF32 = BasicOptimizer<float>;

extern template class BasicOptimizer<double>;
extern template class BasicOptimizer<float>;

}  // namespace qplan::nn
