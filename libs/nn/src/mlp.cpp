#include "qplan/nn/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "qplan/nn/dense_kernels.hpp"

namespace qplan::nn {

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

const char* denseKernelIsa() {
  return dense::kIsa;
}

namespace {
/// Calls f(ActivationFunctor{}) for the runtime activation, so that the
/// kernels are instantiated per activation and the switch stays out of loops.
template <class F>
void withActivation(Activation a, F&& f) {
  switch (a) {
    case Activation::Relu:
      return f(dense::Relu{});
    case Activation::Tanh:
      return f(dense::Tanh{});
    case Activation::Sigmoid:
      return f(dense::Sigmoid{});
    case Activation::LeakyRelu:
      return f(dense::LeakyRelu{});
  }
}

template <class T>
int tilesOf(int batch) {
  return dense::paddedWidth<T>(batch) / dense::kLanes<T>;
}
}  // namespace

template <class T>
BasicMlp<T>::BasicMlp(std::vector<int> sizes, Activation activation)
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

template <class T>
void BasicMlp<T>::initialize(Rng& rng) {
  for (int l = 0; l < layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    const Eigen::Index n = static_cast<Eigen::Index>(sizes_[l + 1]) * (sizes_[l] + 1);
    for (Eigen::Index i = 0; i < n; ++i)
      params_(offsets_[l] + i) = static_cast<T>((2.0 * rng.uniform01() - 1.0) * bound);
  }
}

template <class T>
void BasicMlp<T>::reserve(Workspace& ws, int max_batch) const {
  // A workspace of another network (other layer sizes) is re-sized, never reused.
  if (ws.max_batch >= max_batch && ws.sizes == sizes_) return;
  const int ld = dense::paddedWidth<T>(max_batch);
  ws.input.setZero(inputs(), ld);
  ws.post.resize(layers());
  ws.delta.resize(layers());
  int widest = inputs();
  std::size_t packed = 0;
  for (int l = 0; l < layers(); ++l) {
    packed = std::max(packed, dense::packedWeightsSize<T>(sizes_[l + 1], sizes_[l]));
    ws.post[l].setZero(sizes_[l + 1], ld);
    ws.delta[l].setZero(sizes_[l + 1], ld);
    widest = std::max(widest, sizes_[l + 1]);
  }
  ws.single.assign(3 * static_cast<std::size_t>(widest), T(0));
  ws.packed.assign(packed, T(0));
  ws.max_batch = max_batch;
  ws.sizes = sizes_;
}

template <class T>
void BasicMlp<T>::loadInput(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch,
                            Workspace& ws) const {
  dense::loadPanel(input.data(), inputs(), batch, input.outerStride(), ws.input.data(),
                   ws.input.cols(), tilesOf<T>(batch));
}

template <class T>
void BasicMlp<T>::forwardPanel(const Panel& input_panel, int batch, Workspace& ws) const {
  const int tiles = tilesOf<T>(batch);
  const std::ptrdiff_t ld = ws.input.cols();
  if (input_panel.rows() != inputs() || input_panel.cols() != ld || ws.sizes != sizes_ ||
      batch > ws.max_batch)
    throw std::logic_error(
        "BasicMlp::forwardPanel: the panel or workspace was not reserved for "
        "this network and batch");
  for (int l = 0; l < layers(); ++l) {
    const T* x = l == 0 ? input_panel.data() : ws.post[l - 1].data();
    T* y = ws.post[l].data();
    const int out = sizes_[l + 1], in = sizes_[l];
    if (l + 1 == layers()) {
      dense::panelProduct(weights(l), out, in, 1, out, bias(l), x, ld, tiles, y, ws.packed.data(),
                          dense::Activate<dense::Linear, T>{});
    } else {
      withActivation(activation_, [&](auto act) {
        dense::panelProduct(weights(l), out, in, 1, out, bias(l), x, ld, tiles, y, ws.packed.data(),
                            dense::Activate<decltype(act), T>{});
      });
    }
  }
}

template <class T>
void BasicMlp<T>::forward(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch,
                          Workspace& ws) const {
  loadInput(input, batch, ws);
  forwardPanel(ws.input, batch, ws);
}

template <class T>
void BasicMlp<T>::backwardPanel(const Panel& input_panel, int batch, Workspace& ws,
                                Eigen::Ref<Vector> grad) const {
  const int tiles = tilesOf<T>(batch);
  const std::ptrdiff_t ld = ws.input.cols();
  for (int l = layers() - 1; l >= 0; --l) {
    const int out = sizes_[l + 1], in = sizes_[l];
    if (l + 1 < layers()) {
      // delta_l = (W_{l+1}^T delta_{l+1}) .* f'(z_l)
      const int next = sizes_[l + 2];
      withActivation(activation_, [&](auto act) {
        dense::panelProduct(weights(l + 1), out, next, next, 1, static_cast<const T*>(nullptr),
                            ws.delta[l + 1].data(), ld, tiles, ws.delta[l].data(), ws.packed.data(),
                            dense::TimesSlope<decltype(act), T>{ws.post[l].data(), ld});
      });
    }
    const T* x = l == 0 ? input_panel.data() : ws.post[l - 1].data();
    T* dw = grad.data() + offsets_[l];
    dense::panelGradient(ws.delta[l].data(), out, x, in, ld, tiles, dw,
                         dw + static_cast<std::ptrdiff_t>(out) * in);
  }
}

template <class T>
void BasicMlp<T>::backward(const Eigen::Ref<const Eigen::MatrixXd>& input,
                           const Eigen::Ref<const Eigen::MatrixXd>& output_grad, int batch,
                           Workspace& ws, Eigen::Ref<Vector> grad) const {
  loadInput(input, batch, ws);
  Panel& top = ws.delta.back();
  dense::loadPanel(output_grad.data(), outputs(), batch, output_grad.outerStride(), top.data(),
                   top.cols(), tilesOf<T>(batch));
  backwardPanel(ws.input, batch, ws, grad);
}

template <class T>
const T* BasicMlp<T>::forwardOne(const Eigen::Ref<const Eigen::VectorXd>& input,
                                 Workspace& ws) const {
  const std::size_t width = ws.single.size() / 3;
  T* x = ws.single.data();
  T* buffers[2] = {x + width, x + 2 * width};
  for (int k = 0; k < inputs(); ++k) x[k] = static_cast<T>(input(k));
  for (int l = 0; l < layers(); ++l) {
    T* y = buffers[l % 2];
    const int out = sizes_[l + 1], in = sizes_[l];
    if (l + 1 == layers())
      dense::denseOne<dense::Linear>(weights(l), out, in, bias(l), x, y);
    else
      withActivation(activation_, [&](auto act) {
        dense::denseOne<decltype(act)>(weights(l), out, in, bias(l), x, y);
      });
    x = y;
  }
  return x;
}

template class BasicMlp<double>;
template class BasicMlp<float>;

}  // namespace qplan::nn
