#include "mlp.hpp"

#include <cmath>
#include <stdexcept>

namespace qplan::plugins {

Activation parseActivation(const std::string& name) {
  if (name == "relu") return Activation::Relu;
  if (name == "tanh") return Activation::Tanh;
  if (name == "sigmoid") return Activation::Sigmoid;
  if (name == "leaky_relu") return Activation::LeakyRelu;
  throw std::invalid_argument("unknown activation '" + name +
                              "' (expected relu, tanh, sigmoid or leaky_relu)");
}

const char* toString(Activation a) {
  switch (a) {
    case Activation::Relu:
      return "relu";
    case Activation::Tanh:
      return "tanh";
    case Activation::Sigmoid:
      return "sigmoid";
    case Activation::LeakyRelu:
      return "leaky_relu";
  }
  return "?";
}

namespace {
constexpr double kLeak = 0.01;

template <class In, class Out>
void activate(Activation a, const In& z, Out&& h) {
  switch (a) {
    case Activation::Relu:
      h = z.cwiseMax(0.0);
      break;
    case Activation::Tanh:
      h = z.array().tanh();
      break;
    case Activation::Sigmoid:
      h = (1.0 + (-z.array()).exp()).inverse();
      break;
    case Activation::LeakyRelu:
      h = z.cwiseMax(kLeak * z);
      break;
  }
}

/// delta *= f'(z), given z and h = f(z).
template <class Z, class H, class D>
void applyDerivative(Activation a, const Z& z, const H& h, D&& delta) {
  switch (a) {
    case Activation::Relu:
      delta.array() *= (z.array() > 0.0).template cast<double>();
      break;
    case Activation::Tanh:
      delta.array() *= 1.0 - h.array().square();
      break;
    case Activation::Sigmoid:
      delta.array() *= h.array() * (1.0 - h.array());
      break;
    case Activation::LeakyRelu:
      delta.array() *=
          (z.array() > 0.0).select(1.0, Eigen::ArrayXXd::Constant(z.rows(), z.cols(), kLeak));
      break;
  }
}
}  // namespace

Mlp::Mlp(std::vector<int> sizes, Activation activation)
    : sizes_(std::move(sizes)), activation_(activation) {
  if (sizes_.size() < 2)
    throw std::invalid_argument("an MLP needs at least input and output sizes");
  for (int s : sizes_)
    if (s <= 0) throw std::invalid_argument("MLP layer sizes must be positive");
  Eigen::Index total = 0;
  for (int l = 0; l < layers(); ++l) {
    offsets_.push_back(total);
    total += static_cast<Eigen::Index>(sizes_[l + 1]) * (sizes_[l] + 1);
  }
  params_.setZero(total);
}

Eigen::Map<const Eigen::MatrixXd> Mlp::weights(int layer) const {
  return {params_.data() + offsets_[layer], sizes_[layer + 1], sizes_[layer]};
}
Eigen::Map<const Eigen::VectorXd> Mlp::bias(int layer) const {
  return {params_.data() + offsets_[layer] +
              static_cast<Eigen::Index>(sizes_[layer + 1]) * sizes_[layer],
          sizes_[layer + 1]};
}

void Mlp::initialize(Rng& rng) {
  for (int l = 0; l < layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    const Eigen::Index n = static_cast<Eigen::Index>(sizes_[l + 1]) * (sizes_[l] + 1);
    for (Eigen::Index i = 0; i < n; ++i)
      params_(offsets_[l] + i) = (2.0 * rng.uniform01() - 1.0) * bound;
  }
}

void Mlp::reserve(Workspace& ws, int max_batch) const {
  if (ws.max_batch >= max_batch && static_cast<int>(ws.pre.size()) == layers()) return;
  ws.pre.resize(layers());
  ws.post.resize(layers());
  ws.delta.resize(layers());
  for (int l = 0; l < layers(); ++l) {
    ws.pre[l].setZero(sizes_[l + 1], max_batch);
    ws.post[l].setZero(sizes_[l + 1], max_batch);
    ws.delta[l].setZero(sizes_[l + 1], max_batch);
  }
  ws.max_batch = max_batch;
}

void Mlp::forward(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch, Workspace& ws) const {
  for (int l = 0; l < layers(); ++l) {
    auto z = ws.pre[l].leftCols(batch);
    if (l == 0)
      z.noalias() = weights(l) * input.leftCols(batch);
    else
      z.noalias() = weights(l) * ws.post[l - 1].leftCols(batch);
    z.colwise() += bias(l);
    auto h = ws.post[l].leftCols(batch);
    if (l + 1 == layers())
      h = z;
    else
      activate(activation_, z, h);
  }
}

void Mlp::backward(const Eigen::Ref<const Eigen::MatrixXd>& input,
                   const Eigen::Ref<const Eigen::MatrixXd>& output_grad, int batch, Workspace& ws,
                   Eigen::Ref<Eigen::VectorXd> grad) const {
  grad.setZero();
  for (int l = layers() - 1; l >= 0; --l) {
    auto delta = ws.delta[l].leftCols(batch);
    if (l + 1 == layers()) {
      delta = output_grad.leftCols(batch);
    } else {
      delta.noalias() = weights(l + 1).transpose() * ws.delta[l + 1].leftCols(batch);
      applyDerivative(activation_, ws.pre[l].leftCols(batch), ws.post[l].leftCols(batch), delta);
    }
    Eigen::Map<Eigen::MatrixXd> dW(grad.data() + offsets_[l], sizes_[l + 1], sizes_[l]);
    Eigen::Map<Eigen::VectorXd> db(
        grad.data() + offsets_[l] + static_cast<Eigen::Index>(sizes_[l + 1]) * sizes_[l],
        sizes_[l + 1]);
    if (l == 0)
      dW.noalias() = delta * input.leftCols(batch).transpose();
    else
      dW.noalias() = delta * ws.post[l - 1].leftCols(batch).transpose();
    db = delta.rowwise().sum();
  }
}

}  // namespace qplan::plugins
