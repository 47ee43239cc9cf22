#include <gtest/gtest.h>

#include "qplan/nn/mlp.hpp"
#include "qplan/nn/optimizer.hpp"

namespace qplan::nn {
namespace {

// Loss L = sum(C .* output) so that dL/doutput = C.
double lossOf(const Mlp& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  Mlp::Workspace ws;
  net.reserve(ws, static_cast<int>(x.cols()));
  net.forward(x, static_cast<int>(x.cols()), ws);
  return (net.output(ws, static_cast<int>(x.cols())).array() * c.array()).sum();
}

class MlpGradient : public ::testing::TestWithParam<Activation> {};

TEST_P(MlpGradient, MatchesCentralFiniteDifferences) {
  Mlp net({5, 13, 3}, GetParam());
  Rng rng(7);
  net.initialize(rng);
  const int batch = 6;
  Eigen::MatrixXd x(5, batch), c(3, batch);
  for (int i = 0; i < x.size(); ++i) x(i) = 2 * rng.uniform01() - 1;
  for (int i = 0; i < c.size(); ++i) c(i) = 2 * rng.uniform01() - 1;

  Mlp::Workspace ws;
  net.reserve(ws, batch);
  net.forward(x, batch, ws);
  Eigen::VectorXd grad(net.parameterCount());
  net.backward(x, c, batch, ws, grad);

  const double h = 1e-6;
  for (Eigen::Index i = 0; i < grad.size(); ++i) {
    Mlp plus = net, minus = net;
    plus.parameters()(i) += h;
    minus.parameters()(i) -= h;
    const double numeric = (lossOf(plus, x, c) - lossOf(minus, x, c)) / (2 * h);
    EXPECT_NEAR(grad(i), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Activations, MlpGradient,
                         ::testing::Values(Activation::Tanh, Activation::Relu, Activation::Sigmoid,
                                           Activation::LeakyRelu),
                         [](const auto& p) { return std::string(toString(p.param)); });

TEST(Mlp, ForwardMatchesHandComputedNetwork) {
  Mlp net({2, 2, 1}, Activation::Relu);
  // Layer 0: W = [[1, -1], [0.5, 2]] (column-major), b = [0, -1]; layer 1: W = [1, 3], b = [0.5].
  net.parameters() << 1, 0.5, -1, 2, 0, -1, 1, 3, 0.5;
  Mlp::Workspace ws;
  net.reserve(ws, 1);
  Eigen::Vector2d x(2, 1);
  net.forward(x, 1, ws);
  // hidden = relu([2 - 1, 1 + 2 - 1]) = [1, 2]; out = 1 + 6 + 0.5
  EXPECT_DOUBLE_EQ(net.output(ws, 1)(0, 0), 7.5);
}

TEST(Mlp, RejectsBadShapes) {
  EXPECT_THROW(Mlp({5}, Activation::Tanh), std::invalid_argument);
  EXPECT_THROW(Mlp({5, 0, 3}, Activation::Tanh), std::invalid_argument);
  EXPECT_THROW(parseActivation("swish"), std::invalid_argument);
}

class OptimizerDescent : public ::testing::TestWithParam<OptimizerKind> {};

TEST_P(OptimizerDescent, MinimisesAQuadratic) {
  OptimizerConfig config;
  config.kind = GetParam();
  config.learning_rate = GetParam() == OptimizerKind::Sgd ? 0.1 : 0.05;
  Optimizer opt(config, 3);
  Eigen::VectorXd x(3), target(3);
  x << 3, -2, 1;
  target << -1, 0.5, 2;
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXd grad = 2.0 * (x - target);
    opt.step(x, grad);
  }
  EXPECT_LT((x - target).norm(), 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Kinds, OptimizerDescent,
                         ::testing::Values(OptimizerKind::Sgd, OptimizerKind::RmsProp,
                                           OptimizerKind::Adam),
                         [](const auto& p) { return std::string(toString(p.param)); });

}  // namespace
}  // namespace qplan::nn
