#pragma once
// A small fully connected network on Eigen, for batches stored column-wise.
// Parameters live in one flat vector so optimisers and checkpoints see one
// block; all scratch memory is sized once by reserve(), so forward/backward
// do not allocate afterwards.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "qplan/rng.hpp"

namespace qplan::plugins {

enum class Activation { Relu, Tanh, Sigmoid, LeakyRelu };
Activation parseActivation(const std::string& name);  // throws std::invalid_argument
const char* toString(Activation a);

class Mlp {
 public:
  /// Scratch for one forward (and optional backward) pass.
  struct Workspace {
    std::vector<Eigen::MatrixXd> pre;   // pre-activations per layer, (out x max_batch)
    std::vector<Eigen::MatrixXd> post;  // activations per layer (post.back() = output)
    std::vector<Eigen::MatrixXd> delta;
    int max_batch = 0;
  };

  Mlp() = default;
  /// sizes = {inputs, hidden..., outputs}; hidden layers use `activation`,
  /// the output layer is linear.
  Mlp(std::vector<int> sizes, Activation activation);

  /// PyTorch-style uniform(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weights and biases.
  void initialize(Rng& rng);
  void reserve(Workspace& ws, int max_batch) const;

  /// Output for the first `batch` columns of `input` (inputs x batch), kept in
  /// ws.post.back(). Precondition: batch <= ws.max_batch.
  void forward(const Eigen::Ref<const Eigen::MatrixXd>& input, int batch, Workspace& ws) const;
  /// Output block of the last forward pass.
  Eigen::Block<Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true> output(Workspace& ws,
                                                                             int batch) const {
    return ws.post.back().leftCols(batch);
  }
  /// Accumulates dLoss/dparams into `grad` (zeroed first) from dLoss/doutput
  /// (outputs x batch), using the activations of the last forward pass on `input`.
  void backward(const Eigen::Ref<const Eigen::MatrixXd>& input,
                const Eigen::Ref<const Eigen::MatrixXd>& output_grad, int batch, Workspace& ws,
                Eigen::Ref<Eigen::VectorXd> grad) const;

  Eigen::VectorXd& parameters() { return params_; }
  const Eigen::VectorXd& parameters() const { return params_; }
  std::size_t parameterCount() const { return static_cast<std::size_t>(params_.size()); }
  const std::vector<int>& sizes() const { return sizes_; }
  Activation activation() const { return activation_; }
  int inputs() const { return sizes_.front(); }
  int outputs() const { return sizes_.back(); }

 private:
  int layers() const { return static_cast<int>(sizes_.size()) - 1; }
  Eigen::Map<const Eigen::MatrixXd> weights(int layer) const;
  Eigen::Map<const Eigen::VectorXd> bias(int layer) const;

  std::vector<int> sizes_;
  std::vector<Eigen::Index> offsets_;  // start of each layer's [W | b] block
  Activation activation_ = Activation::Tanh;
  Eigen::VectorXd params_;
};

}  // namespace qplan::plugins
