// The small-layer kernels (dense_kernels.hpp) through BasicMlp, and the
// `precision: float32|float64` option of DoubleBpQ: gradients across tile
// boundaries in both precisions, the one-sample path against the batch path,
// float32 determinism, checkpoint resume and file round trips.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "double_bp_q.hpp"
#include "double_bp_q_test_support.hpp"
#include "qplan/errors.hpp"
#include "qplan/nn/dense_kernels.hpp"
#include "qplan/nn/mlp.hpp"

namespace qplan::plugins {
namespace {

Eigen::MatrixXd randomMatrix(int rows, int cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = 2 * rng.uniform01() - 1;
  return m;
}

// Loss L = sum(C .* output), so dL/doutput = C; evaluated in double.
template <class T>
double lossOf(const BasicMlp<T>& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  typename BasicMlp<T>::Workspace ws;
  net.reserve(ws, static_cast<int>(x.cols()));
  net.forward(x, static_cast<int>(x.cols()), ws);
  return (net.output(ws, static_cast<int>(x.cols())).template cast<double>().array() * c.array())
      .sum();
}

template <class T>
Eigen::VectorXd gradientOf(const BasicMlp<T>& net, const Eigen::MatrixXd& x,
                           const Eigen::MatrixXd& c) {
  typename BasicMlp<T>::Workspace ws;
  const int batch = static_cast<int>(x.cols());
  net.reserve(ws, batch + 5);  // a workspace wider than the batch
  net.forward(x, batch, ws);
  typename BasicMlp<T>::Vector grad(net.parameterCount());
  net.backward(x, c, batch, ws, grad);
  return grad.template cast<double>();
}

struct KernelCase {
  Activation activation;
  int batch;
};

class DenseKernelGradient : public ::testing::TestWithParam<KernelCase> {};

// Layer widths off the row blocks (13, 5, 3) and batches off the tiles (1, 9,
// 19 samples against 8- and 16-lane tiles): remainders and padding in every kernel.
TEST_P(DenseKernelGradient, Float64MatchesCentralFiniteDifferences) {
  Mlp net({7, 13, 5, 3}, GetParam().activation);
  Rng rng(17);
  net.initialize(rng);
  const int batch = GetParam().batch;
  const Eigen::MatrixXd x = randomMatrix(7, batch, rng);
  const Eigen::MatrixXd c = randomMatrix(3, batch, rng);
  const Eigen::VectorXd grad = gradientOf(net, x, c);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < grad.size(); ++i) {
    Mlp plus = net, minus = net;
    plus.parameters()(i) += h;
    minus.parameters()(i) -= h;
    const double numeric = (lossOf(plus, x, c) - lossOf(minus, x, c)) / (2 * h);
    EXPECT_NEAR(grad(i), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "parameter " << i;
  }
}

// float32 central differences are too coarse to check a gradient to more than
// two digits, so float32 is checked against the float64 gradient at the same
// (float-representable) parameters, and finite differences separately.
TEST_P(DenseKernelGradient, Float32MatchesFloat64AndFiniteDifferences) {
  MlpF32 net32({7, 13, 5, 3}, GetParam().activation);
  Rng rng(17);
  net32.initialize(rng);
  Mlp net64({7, 13, 5, 3}, GetParam().activation);
  net64.parameters() = net32.parameters().cast<double>();
  const int batch = GetParam().batch;
  Eigen::MatrixXd x = randomMatrix(7, batch, rng);
  x = x.cast<float>().cast<double>();  // exactly representable inputs
  const Eigen::MatrixXd c = randomMatrix(3, batch, rng);
  const Eigen::VectorXd g32 = gradientOf(net32, x, c), g64 = gradientOf(net64, x, c);
  ASSERT_EQ(g32.size(), g64.size());
  for (Eigen::Index i = 0; i < g32.size(); ++i)
    EXPECT_NEAR(g32(i), g64(i), 1e-4 * std::max(1.0, std::abs(g64(i)))) << "parameter " << i;
  const float h = 1e-2f;
  for (Eigen::Index i = 0; i < g32.size(); ++i) {
    MlpF32 plus = net32, minus = net32;
    plus.parameters()(i) += h;
    minus.parameters()(i) -= h;
    const double numeric = (lossOf(plus, x, c) - lossOf(minus, x, c)) / (2.0 * h);
    // Relu kinks inside ±h make single parameters deviate; tanh is smooth.
    const double tolerance = GetParam().activation == Activation::Tanh ? 2e-2 : 0.2;
    EXPECT_NEAR(g32(i), numeric, tolerance * std::max(1.0, std::abs(numeric))) << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(
    ActivationsAndBatches, DenseKernelGradient,
    ::testing::Values(KernelCase{Activation::Relu, 1}, KernelCase{Activation::Relu, 9},
                      KernelCase{Activation::Relu, 19}, KernelCase{Activation::Tanh, 1},
                      KernelCase{Activation::Tanh, 9}, KernelCase{Activation::Tanh, 19}),
    [](const ::testing::TestParamInfo<KernelCase>& p) {
      return std::string(toString(p.param.activation)) + "_batch" + std::to_string(p.param.batch);
    });

template <class T>
void expectForwardOneIsTheBatchColumn(Activation activation, const std::vector<int>& sizes) {
  BasicMlp<T> net(sizes, activation);
  Rng rng(3);
  net.initialize(rng);
  const int outputs = sizes.back();
  const Eigen::MatrixXd x = randomMatrix(sizes.front(), 11, rng);
  typename BasicMlp<T>::Workspace batch_ws, one_ws;
  net.reserve(batch_ws, 11);
  net.reserve(one_ws, 1);
  net.forward(x, 11, batch_ws);
  for (int i = 0; i < 11; ++i) {
    const T* one = net.forwardOne(x.col(i), one_ws);
    for (int o = 0; o < outputs; ++o)
      EXPECT_EQ(one[o], net.output(batch_ws, 11)(o, i)) << "sample " << i << " output " << o;
  }
}

// The paper's small network, and the qplan set's, whose 64-wide layers run
// denseOne's blocked path (kOneBlock tiles of outputs) on every instruction set.
TEST(DenseKernels, ForwardOneIsBitIdenticalToTheBatchColumn) {
  for (const std::vector<int>& sizes : {std::vector<int>{5, 13, 4}, {150, 64, 64, 4}, {7, 33, 3}})
    for (Activation a :
         {Activation::Relu, Activation::Tanh, Activation::Sigmoid, Activation::LeakyRelu}) {
      SCOPED_TRACE(::testing::Message() << toString(a) << ", " << sizes.front() << " inputs");
      expectForwardOneIsTheBatchColumn<double>(a, sizes);
      expectForwardOneIsTheBatchColumn<float>(a, sizes);
    }
}

TEST(DenseKernels, ReportsTheInstructionSet) {
  const std::string isa = denseKernelIsa();
  EXPECT_TRUE(isa == "sse2" || isa == "avx" || isa == "avx2" || isa == "avx512f") << isa;
  // The width of a tile follows the same macros as the name.
  EXPECT_EQ(nn::dense::kTileBytes, isa == "avx512f" ? 64 : isa == "sse2" ? 16 : 32) << isa;
}

// ---------------------------------------------------------------------------
// DoubleBpQ precision
// ---------------------------------------------------------------------------

using dbq_test::context;
using dbq_test::makeBatch;
using dbq_test::makePolicy;

Params float32Params() {
  Params p("policy");
  p.set("precision", "float32");
  return p;
}

/// `calls` learning calls on batches drawn from seeds first_seed, first_seed + 1, ...
void train(DoubleBpQ& policy, int calls, std::uint64_t first_seed) {
  Eigen::VectorXd td(64);
  for (int i = 0; i < calls; ++i) policy.learn(makeBatch(64, first_seed + i, false), td);
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "qplan_test_precision_" + std::to_string(getpid()) + "_" + name;
}

TEST(DoubleBpQPrecision, DefaultIsFloat64AndBadValuesNameTheKey) {
  EXPECT_EQ(makePolicy(Params("policy"))->precision(), Precision::Float64);
  auto f32 = makePolicy(float32Params());
  EXPECT_EQ(f32->precision(), Precision::Float32);
  EXPECT_THROW(f32->evalNetwork(), std::logic_error);
  DoubleBpQ policy;
  Params p("policy");
  p.set("precision", "float16");
  try {
    policy.configure(p, context());
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("precision"), std::string::npos) << msg;
    EXPECT_NE(msg.find("float32 or float64"), std::string::npos) << msg;
  }
}

TEST(DoubleBpQPrecision, Float32InitialisationIsTheFloat64OneRounded) {
  const Eigen::VectorXd w64 = makePolicy(Params("policy"), 5)->evalParameters();
  const Eigen::VectorXd w32 = makePolicy(float32Params(), 5)->evalParameters();
  EXPECT_EQ(w32, w64.cast<float>().cast<double>());
}

TEST(DoubleBpQPrecision, Float32TwoRunsWithTheSameSeedAreBitIdentical) {
  for (bool dueling : {false, true}) {
    SCOPED_TRACE(dueling ? "dueling" : "plain");
    Params p = float32Params();
    p.set("dueling", dueling).set("replace_size", 7).set("activation", "relu");
    auto a = makePolicy(p, 9), b = makePolicy(p, 9);
    train(*a, 60, 100);
    train(*b, 60, 100);
    EXPECT_EQ(a->evalParameters(), b->evalParameters());
    EXPECT_EQ(a->targetParameters(), b->targetParameters());
    EXPECT_NE(a->evalParameters(), makePolicy(p, 9)->evalParameters());  // it did learn
  }
}

// One SGD step in float32 moves the weights as the float64 step does (from
// the same rounded start), for both heads: the float32 learning call computes
// the same gradient.
TEST(DoubleBpQPrecision, Float32LearnStepMatchesFloat64) {
  for (bool dueling : {false, true}) {
    for (const char* activation : {"relu", "tanh"}) {
      SCOPED_TRACE(::testing::Message() << (dueling ? "dueling " : "plain ") << activation);
      Params p32 = float32Params();
      p32.set("dueling", dueling).set("optimizer", "sgd").set("lr", 0.01);
      p32.set("activation", activation);
      auto f32 = makePolicy(p32, 4);
      Params p64("policy");
      p64.set("dueling", dueling).set("optimizer", "sgd").set("lr", 0.01);
      p64.set("activation", activation);
      auto f64 = makePolicy(p64, 4);
      const Eigen::VectorXd start = f32->evalParameters();
      // Start the float64 policy from the float32 weights (exact in double).
      const std::string file =
          tempPath(std::string("start_") + activation + (dueling ? "_dueling" : "") + ".qw");
      f32->save(file);
      f64->load(file);
      std::remove(file.c_str());
      const Batch batch = makeBatch(64, 31, false);
      Eigen::VectorXd td32(64), td64(64);
      const double loss32 = f32->learn(batch, td32).loss;
      const double loss64 = f64->learn(batch, td64).loss;
      EXPECT_NEAR(loss32, loss64, 1e-5 * std::max(1.0, loss64));
      EXPECT_LT((td32 - td64).cwiseAbs().maxCoeff(), 1e-5);
      const Eigen::VectorXd step32 = f32->evalParameters() - start;
      const Eigen::VectorXd step64 = f64->evalParameters() - start;
      ASSERT_GT(step64.cwiseAbs().maxCoeff(), 0.0);
      // float32 weights around 0.5 carry ~3e-8 of rounding per step.
      EXPECT_LT((step32 - step64).cwiseAbs().maxCoeff(),
                1e-3 * step64.cwiseAbs().maxCoeff() + 1e-7);
    }
  }
}

TEST(DoubleBpQPrecision, Float32CheckpointResumeIsBitIdentical) {
  Params p = float32Params();
  p.set("replace_size", 5).set("dueling", true).set("transfer_l2", 0.1);
  auto straight = makePolicy(p, 3);
  train(*straight, 40, 200);

  auto first = makePolicy(p, 3);
  train(*first, 17, 200);
  const std::string file = tempPath("resume.ckpt");
  first->saveCheckpoint(file);
  auto resumed = makePolicy(p, 777);
  resumed->loadCheckpoint(file);
  EXPECT_EQ(resumed->learnCalls(), 17);
  train(*resumed, 23, 217);
  EXPECT_EQ(resumed->evalParameters(), straight->evalParameters());
  EXPECT_EQ(resumed->targetParameters(), straight->targetParameters());

  // A float32 checkpoint does not resume a float64 policy (nor the reverse).
  Params p64("policy");
  p64.set("replace_size", 5).set("dueling", true);
  auto other = makePolicy(p64, 3);
  try {
    other->loadCheckpoint(file);
    ADD_FAILURE() << "no FileFormatError";
  } catch (const FileFormatError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find("precision=float32"), std::string::npos) << msg;
  }
  const std::string file64 = tempPath("resume64.ckpt");
  other->saveCheckpoint(file64);
  EXPECT_THROW(makePolicy(p, 3)->loadCheckpoint(file64), FileFormatError);
  std::remove(file.c_str());
  std::remove(file64.c_str());
}

TEST(DoubleBpQPrecision, Float32WeightsFileRoundTripIsExact) {
  auto a = makePolicy(float32Params(), 11);
  train(*a, 12, 300);
  const std::string file = tempPath("f32.qw");
  a->save(file);
  auto b = makePolicy(float32Params(), 12);
  b->load(file);
  std::remove(file.c_str());
  EXPECT_EQ(b->evalParameters(), a->evalParameters());
  EXPECT_EQ(b->targetParameters(), a->targetParameters());
  Rng rng(8);
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd obs(5);
    for (int k = 0; k < 5; ++k) obs(k) = rng.uniform01();
    EXPECT_EQ(b->qValues(obs), a->qValues(obs));
    EXPECT_EQ(b->act(obs, ActionMask::all(3), ActMode::Greedy, rng),
              a->act(obs, ActionMask::all(3), ActMode::Greedy, rng));
  }
}

TEST(DoubleBpQPrecision, Float32LearnAndActDoNotAllocateAfterWarmUp) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  for (bool dueling : {false, true}) {
    Params p = float32Params();
    p.set("dueling", dueling).set("replace_size", 3).set("grad_clip_norm", 1.0);
    auto policy = makePolicy(p);
    const Batch batch = makeBatch(64, 7, false);
    Eigen::VectorXd td(64);
    policy->learn(batch, td);
    const Eigen::VectorXd obs = Eigen::VectorXd::Constant(5, 0.3);
    Rng rng(1);
    qplan::test::AllocationScope scope;
    for (int i = 0; i < 10; ++i) {
      policy->learn(batch, td);
      policy->act(obs, ActionMask::all(3), ActMode::Greedy, rng);
    }
    EXPECT_EQ(scope.count(), 0u) << (dueling ? "dueling" : "plain");
  }
}

}  // namespace
}  // namespace qplan::plugins
