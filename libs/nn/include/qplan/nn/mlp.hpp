#pragma once
// A small fully connected network in float64 (Mlp) or float32 (MlpF32).
// Parameters live in one flat vector (per layer a column-major W, then b) so
// optimisers and checkpoints see one block. Batches enter column-wise (one
// sample per column, as in Batch) and are transposed once into the
// batch-contiguous panels of dense_kernels.hpp; all scratch memory is sized
// once by reserve(), so forward/backward do not allocate afterwards.
// Thread safety: const methods may run concurrently on distinct Workspaces.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "qplan/rng.hpp"

namespace qplan::nn {

enum class Activation { Relu, Tanh, Sigmoid, LeakyRelu };
Activation parseActivation(const std::string& name);  // throws std::invalid_argument
const char* toString(Activation a);

/// The instruction set the dense kernels were compiled for ("sse2" in the
/// portable build), for benchmark labels.
const char* denseKernelIsa();

template <class T>
class BasicMlp {
 public:
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  /// features x batch, batch contiguous (dense_kernels.hpp); cols() is the
  /// padded width ld.
  using Panel = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Scratch for one forward (and optional backward) pass.
  struct Workspace {
    Panel input;               // inputs x ld: the batch of the last forward pass
    std::vector<Panel> post;   // activations per layer (post.back() = output)
    std::vector<Panel> delta;  // dLoss/d(pre-activation) per layer
    std::vector<T> single;     // forwardOne: input and two layer buffers
    std::vector<T> packed;     // weights as broadcast tiles (dense::panelProduct)
    int max_batch = 0;
    std::vector<int> sizes;  // the layer sizes it was reserved for
  };

  BasicMlp() = default;
  /// sizes = {inputs, hidden..., outputs}; hidden layers use `activation`,
  /// the output layer is linear.
  BasicMlp(std::vector<int> sizes, Activation activation);

  /// PyTorch-style uniform(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weights and
  /// biases, drawn in double and rounded to T.
  void initialize(Rng& rng);
  void reserve(Workspace& ws, int max_batch) const;

  /// Copies the first `batch` columns of `input` (inputs x batch) into
  /// ws.input. Precondition: batch <= ws.max_batch.
  void loadInput(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch, Workspace& ws) const;
  /// Forward pass on `input_panel` (inputs x ws' ld, e.g. another
  /// workspace's ws.input), outputs in ws.post.back().
  void forwardPanel(const Panel& input_panel, int batch, Workspace& ws) const;
  /// loadInput + forwardPanel.
  void forward(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch, Workspace& ws) const;
  /// Output block (outputs x batch) of the last forward pass.
  auto output(Workspace& ws, int batch) const { return ws.post.back().leftCols(batch); }

  /// Writes dLoss/dparams into `grad` from dLoss/doutput already stored in
  /// ws.delta.back() (zero in the padding columns), using the activations of
  /// the last forward pass on `input_panel`.
  void backwardPanel(const Panel& input_panel, int batch, Workspace& ws,
                     Eigen::Ref<Vector> grad) const;
  /// Accumulates dLoss/dparams into `grad` (zeroed first) from dLoss/doutput
  /// (outputs x batch), using the activations of the last forward pass on `input`.
  void backward(const Eigen::Ref<const Eigen::MatrixXd>& input,
                const Eigen::Ref<const Eigen::MatrixXd>& output_grad, int batch, Workspace& ws,
                Eigen::Ref<Vector> grad) const;

  /// One sample, without panels (the act() path): returns the outputs, kept
  /// in ws.single. Bit-identical to column 0 of forward() on that sample.
  const T* forwardOne(const Eigen::Ref<const Eigen::VectorXd>& input, Workspace& ws) const;

  Vector& parameters() { return params_; }
  const Vector& parameters() const { return params_; }
  std::size_t parameterCount() const { return static_cast<std::size_t>(params_.size()); }
  const std::vector<int>& sizes() const { return sizes_; }
  Activation activation() const { return activation_; }
  int inputs() const { return sizes_.front(); }
  int outputs() const { return sizes_.back(); }

 private:
  int layers() const { return static_cast<int>(sizes_.size()) - 1; }
  const T* weights(int layer) const { return params_.data() + offsets_[layer]; }
  const T* bias(int layer) const {
    return weights(layer) + static_cast<Eigen::Index>(sizes_[layer + 1]) * sizes_[layer];
  }

  std::vector<int> sizes_;
  std::vector<Eigen::Index> offsets_;  // start of each layer's [W | b] block
  Activation activation_ = Activation::Tanh;
  Vector params_;
};

using Mlp = BasicMlp<double>;
using MlpF32 = BasicMlp<float>;

extern template class BasicMlp<double>;
extern template class BasicMlp<float>;

}  // namespace qplan::nn
