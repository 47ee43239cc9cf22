#include "optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include "qplan/errors.hpp"

namespace qplan::plugins {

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

Optimizer::Optimizer(OptimizerConfig config, Eigen::Index parameter_count)
    : config_(config),
      m_(Eigen::VectorXd::Zero(parameter_count)),
      v_(Eigen::VectorXd::Zero(parameter_count)) {}

void Optimizer::reset() {
  m_.setZero();
  v_.setZero();
  steps_ = 0;
}

void Optimizer::saveState(StateWriter& out, const std::string& prefix) const {
  out.putString(prefix + "kind", toString(config_.kind));
  out.putInt(prefix + "steps", steps_);
  out.putArray(prefix + "m", m_.data(), static_cast<std::size_t>(m_.size()));
  out.putArray(prefix + "v", v_.data(), static_cast<std::size_t>(v_.size()));
}

void Optimizer::loadState(const StateReader& in, const std::string& prefix) {
  const std::string kind = in.getString(prefix + "kind");
  if (kind != toString(config_.kind))
    throw FileFormatError(in.path() + ": checkpoint of optimizer " + kind + ", this policy uses " +
                          toString(config_.kind));
  const std::int64_t steps = in.getInt(prefix + "steps");
  const auto m = in.getArray(prefix + "m", static_cast<std::size_t>(m_.size()));
  const auto v = in.getArray(prefix + "v", static_cast<std::size_t>(v_.size()));
  m_ = Eigen::Map<const Eigen::VectorXd>(m.data(), m_.size());
  v_ = Eigen::Map<const Eigen::VectorXd>(v.data(), v_.size());
  steps_ = static_cast<long>(steps);
}

void Optimizer::step(Eigen::Ref<Eigen::VectorXd> params, Eigen::Ref<Eigen::VectorXd> grad) {
  if (config_.grad_clip_norm > 0.0) {
    const double norm = grad.norm();
    if (norm > config_.grad_clip_norm) grad *= config_.grad_clip_norm / norm;
  }
  const double lr = config_.learning_rate;
  switch (config_.kind) {
    case OptimizerKind::Sgd:
      params -= lr * grad;
      break;
    case OptimizerKind::RmsProp:
      v_ = config_.rms_decay * v_ + (1.0 - config_.rms_decay) * grad.cwiseAbs2();
      params.array() -= lr * grad.array() / (v_.array().sqrt() + config_.epsilon);
      break;
    case OptimizerKind::Adam: {
      ++steps_;
      m_ = config_.beta1 * m_ + (1.0 - config_.beta1) * grad;
      v_ = config_.beta2 * v_ + (1.0 - config_.beta2) * grad.cwiseAbs2();
      const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(steps_));
      const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(steps_));
      params.array() -= lr * (m_.array() / c1) / ((v_.array() / c2).sqrt() + config_.epsilon);
      break;
    }
  }
}

}  // namespace qplan::plugins
