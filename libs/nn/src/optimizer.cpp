#include "qplan/nn/optimizer.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "qplan/errors.hpp"

namespace qplan::nn {

OptimizerKind parseOptimizer(const std::string& name) {
  if (name == "sgd") return OptimizerKind::Sgd;
  if (name == "rmsprop") return OptimizerKind::RmsProp;
  if (name == "adam") return OptimizerKind::Adam;
  throw std::invalid_argument("unknown optimizer '" + name + "' (expected sgd, rmsprop or adam)");
}

const char* toString(OptimizerKind k) {
  switch (k) {
    case OptimizerKind::Sgd:
      return "sgd";
    case OptimizerKind::RmsProp:
      return "rmsprop";
    case OptimizerKind::Adam:
      return "adam";
  }
  return "?";
}

template <class T>
BasicOptimizer<T>::BasicOptimizer(OptimizerConfig config, Eigen::Index parameter_count)
    : config_(config), m_(Vector::Zero(parameter_count)), v_(Vector::Zero(parameter_count)) {}

template <class T>
void BasicOptimizer<T>::reset() {
  m_.setZero();
  v_.setZero();
  steps_ = 0;
}

template <class T>
void BasicOptimizer<T>::saveState(StateWriter& out, const std::string& prefix) const {
  out.putString(prefix + "kind", toString(config_.kind));
  out.putInt(prefix + "steps", steps_);
  const Eigen::VectorXd m = m_.template cast<double>(), v = v_.template cast<double>();
  out.putArray(prefix + "m", m.data(), static_cast<std::size_t>(m.size()));
  out.putArray(prefix + "v", v.data(), static_cast<std::size_t>(v.size()));
}

template <class T>
void BasicOptimizer<T>::loadState(const StateReader& in, const std::string& prefix) {
  const std::string kind = in.getString(prefix + "kind");
  if (kind != toString(config_.kind))
    throw FileFormatError(in.path() + ": checkpoint of optimizer " + kind + ", this policy uses " +
                          toString(config_.kind));
  const std::int64_t steps = in.getInt(prefix + "steps");
  const auto m = in.getArray(prefix + "m", static_cast<std::size_t>(m_.size()));
  const auto v = in.getArray(prefix + "v", static_cast<std::size_t>(v_.size()));
  m_ = Eigen::Map<const Eigen::VectorXd>(m.data(), m_.size()).template cast<T>();
  v_ = Eigen::Map<const Eigen::VectorXd>(v.data(), v_.size()).template cast<T>();
  steps_ = static_cast<long>(steps);
}

template <class T>
void BasicOptimizer<T>::step(Eigen::Ref<Vector> params, Eigen::Ref<Vector> grad) {
  if (config_.grad_clip_norm > 0.0) {
    const T norm = grad.norm();
    if (norm > static_cast<T>(config_.grad_clip_norm))
      grad *= static_cast<T>(config_.grad_clip_norm) / norm;
  }
  const T lr = static_cast<T>(config_.learning_rate);
  const T eps = static_cast<T>(config_.epsilon);
  const Eigen::Index n = params.size();
  T* p = params.data();
  const T* g = grad.data();
  T* m = m_.data();
  T* v = v_.data();
  switch (config_.kind) {
    case OptimizerKind::Sgd:
      for (Eigen::Index i = 0; i < n; ++i) p[i] -= lr * g[i];
      break;
    case OptimizerKind::RmsProp: {
      const T decay = static_cast<T>(config_.rms_decay), rest = T(1) - decay;
      for (Eigen::Index i = 0; i < n; ++i) {
        v[i] = decay * v[i] + rest * (g[i] * g[i]);
        p[i] -= lr * g[i] / (std::sqrt(v[i]) + eps);
      }
      break;
    }
    case OptimizerKind::Adam: {
      ++steps_;
      const T b1 = static_cast<T>(config_.beta1), b2 = static_cast<T>(config_.beta2);
      const T rest1 = T(1) - b1, rest2 = T(1) - b2;
      // Bias corrections folded into scalars: lr * (m / c1) / (sqrt(v / c2) + eps)
      // = (lr / c1) * m / (sqrt(v) / sqrt(c2) + eps).
      const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(steps_));
      const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(steps_));
      const T step_size = static_cast<T>(config_.learning_rate / c1);
      const T inv_sqrt_c2 = static_cast<T>(1.0 / std::sqrt(c2));
      for (Eigen::Index i = 0; i < n; ++i) {
        m[i] = b1 * m[i] + rest1 * g[i];
        v[i] = b2 * v[i] + rest2 * (g[i] * g[i]);
        p[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_c2 + eps);
      }
      break;
    }
  }
}

template class BasicOptimizer<double>;
template class BasicOptimizer<float>;

}  // namespace qplan::nn
