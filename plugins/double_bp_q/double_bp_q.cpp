#include "double_bp_q.hpp"

#include <stdexcept>

#include "double_q_target.hpp"
#include "qplan/action_choice.hpp"
#include "qplan/errors.hpp"
#include "qplan/memory_budget.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "double_bp_q";

template <class T>
Eigen::Matrix<T, Eigen::Dynamic, 1> fromDouble(const double* values, std::size_t count) {
  return Eigen::Map<const Eigen::VectorXd>(values, static_cast<Eigen::Index>(count))
      .template cast<T>();
}
}  // namespace

DoubleBpQ::DoubleBpQ() = default;
DoubleBpQ::~DoubleBpQ() = default;

void DoubleBpQ::configure(Params& params, const PolicyContext& context) {
  std::vector<int> sizes{context.observation_space.dim()};
  for (auto h : params.getIntList("hidden", {13})) {
    if (h <= 0 || h > 4096) params.fail("hidden", "layer sizes must be in [1, 4096]");
    sizes.push_back(static_cast<int>(h));
  }
  actions_ = context.action_space.n;
  dueling_ = params.getBool("dueling", false);
  sizes.push_back(dueling_ ? actions_ + 1 : actions_);
  Activation activation{};
  try {
    activation = parseActivation(params.getString("activation", "tanh"));
  } catch (const std::invalid_argument& e) {
    params.fail("activation", e.what());
  }
  const std::string precision = params.getString("precision", "float64");
  if (precision != "float64" && precision != "float32")
    params.fail("precision", "expected float32 or float64, got '" + precision + "'");

  OptimizerConfig opt;
  try {
    opt.kind = parseOptimizer(params.getString("optimizer", "adam"));
  } catch (const std::invalid_argument& e) {
    params.fail("optimizer", e.what());
  }
  opt.learning_rate = params.getDoubleIn("lr", 1e-12, 10.0, 0.001);
  opt.grad_clip_norm = params.getDoubleIn("grad_clip_norm", 0.0, 1e9, 0.0);
  opt.epsilon = params.getDoubleIn("optimizer_epsilon", 1e-12, 1.0, opt.epsilon);
  transfer_l2_ = params.getDoubleIn("transfer_l2", 0.0, 1e6, 0.0);
  gamma_ = params.getDoubleIn("gamma", 0.0, 1.0, 0.95);
  params.declareAlias("replace_size", "target_update_period");  // the paper's name (Table 2)
  target_update_period_ =
      static_cast<int>(params.getIntIn("target_update_period", 1, 100000000, 20));

  schedule_ = readExploitationSchedule(params);

  // Parameters of the online and target networks, the gradient and the
  // optimiser's moments (Adam 2, RMSProp 1, SGD 0 per parameter), plus the
  // activations of one observation; the learning batch's are sized at the
  // first learn() (training.batch_size is not known here).
  double parameters = 0.0, widths = 0.0;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    parameters += (static_cast<double>(sizes[i]) + 1.0) * static_cast<double>(sizes[i + 1]);
    widths += static_cast<double>(sizes[i + 1]);
  }
  const double moments = opt.kind == OptimizerKind::Adam      ? 2.0
                         : opt.kind == OptimizerKind::RmsProp ? 1.0
                                                              : 0.0;
  const double scalar_bytes = precision == "float32" ? sizeof(float) : sizeof(double);
  requireMemory(params, "hidden", scalar_bytes * ((3.0 + moments) * parameters + 3.0 * widths),
                "a network of " + std::to_string(static_cast<long long>(parameters)) +
                    " parameters (two copies, gradient and " + toString(opt.kind) + " state)");

  f64_.reset();
  f32_.reset();
  if (precision == "float32")
    setUp(f32_, sizes, activation, opt, context.seed);
  else
    setUp(f64_, sizes, activation, opt, context.seed);
  learn_calls_ = 0;
}

template <class T>
void DoubleBpQ::setUp(std::unique_ptr<DoubleBpQNetworks<T>>& nets, const std::vector<int>& sizes,
                      Activation activation, const OptimizerConfig& opt, std::uint64_t seed) {
  nets = std::make_unique<DoubleBpQNetworks<T>>();
  nets->eval = BasicMlp<T>(sizes, activation);
  Rng init(seed);
  nets->eval.initialize(init);
  nets->target = nets->eval;
  nets->optimizer = BasicOptimizer<T>(opt, static_cast<Eigen::Index>(nets->eval.parameterCount()));
  nets->grad.setZero(static_cast<Eigen::Index>(nets->eval.parameterCount()));
  nets->eval.reserve(nets->act_ws, 1);
  nets->q_single.setZero(actions_);
}

template <class Raw, class Q>
void DoubleBpQ::toQ(const Raw& raw, int n, Q& q) const {
  using T = typename Q::Scalar;
  for (int i = 0; i < n; ++i) {
    if (!dueling_) {
      for (int a = 0; a < actions_; ++a) q(a, i) = raw(a, i);
      continue;
    }
    T sum = raw(0, i);
    for (int a = 1; a < actions_; ++a) sum += raw(a, i);
    const T centre = raw(actions_, i) - sum / static_cast<T>(actions_);
    for (int a = 0; a < actions_; ++a) q(a, i) = centre + raw(a, i);
  }
}

template <class T>
void DoubleBpQ::reserve(DoubleBpQNetworks<T>& nets, int batch) {
  if (nets.eval_ws.max_batch >= batch) return;
  nets.eval.reserve(nets.eval_ws, batch);
  nets.eval.reserve(nets.eval_next_ws, batch);
  nets.target.reserve(nets.target_next_ws, batch);
  nets.targets.setZero(batch);
  nets.q_eval_next.setZero(actions_, batch);
  nets.q_target_next.setZero(actions_, batch);
  nets.q_eval.setZero(actions_, batch);
}

Eigen::VectorXd DoubleBpQ::qValues(const Eigen::Ref<const Eigen::VectorXd>& observation) {
  return visit([&](auto& nets) -> Eigen::VectorXd {
    const auto* raw = nets.eval.forwardOne(observation, nets.act_ws);
    const Eigen::Map<const std::decay_t<decltype(nets.q_single)>> raw_column(raw,
                                                                             nets.eval.outputs());
    toQ(raw_column, 1, nets.q_single);
    return nets.q_single.template cast<double>();
  });
}

template <class T>
int DoubleBpQ::actWith(DoubleBpQNetworks<T>& nets,
                       const Eigen::Ref<const Eigen::VectorXd>& observation,
                       const ActionMask& mask) {
  const T* raw = nets.eval.forwardOne(observation, nets.act_ws);
  const Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> raw_column(raw, nets.eval.outputs());
  toQ(raw_column, 1, nets.q_single);
  return maskedArgmax(nets.q_single, mask);
}

int DoubleBpQ::act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
                   ActMode mode, Rng& rng) {
  if (mask.none()) throw std::logic_error("double_bp_q: act() called with no legal action");
  if (mode == ActMode::Explore && !rng.bernoulli(exploitationRate()))
    return randomAllowedAction(mask, rng);
  return visit([&](auto& nets) { return actWith(nets, observation, mask); });
}

LearnResult DoubleBpQ::learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) {
  return visit([&](auto& nets) { return learnWith(nets, batch, td_errors); });
}

template <class T>
LearnResult DoubleBpQ::learnWith(DoubleBpQNetworks<T>& nets, const Batch& batch,
                                 Eigen::Ref<Eigen::VectorXd> td_errors) {
  const int n = batch.size();
  reserve(nets, n);
  // Double-DQN targets: s' is transposed once and read by both networks.
  nets.eval.loadInput(batch.next_observations, n, nets.eval_next_ws);
  const auto& next_panel = nets.eval_next_ws.input;
  nets.eval.forwardPanel(next_panel, n, nets.eval_next_ws);
  nets.target.forwardPanel(next_panel, n, nets.target_next_ws);
  toQ(nets.eval_next_ws.post.back(), n, nets.q_eval_next);
  toQ(nets.target_next_ws.post.back(), n, nets.q_target_next);
  doubleQTargets(nets.q_eval_next.leftCols(n), nets.q_target_next.leftCols(n), batch.rewards,
                 batch.terminated, batch.next_masks, gamma_, n, nets.targets);

  auto& ws = nets.eval_ws;
  nets.eval.forward(batch.observations, n, ws);
  toQ(ws.post.back(), n, nets.q_eval);
  // dLoss/doutput straight into the output layer's delta panel (padding zero).
  auto& out_grad = ws.delta.back();
  out_grad.setZero();
  double loss = 0.0;
  const T scale = T(1) / static_cast<T>(n);
  for (int i = 0; i < n; ++i) {
    const int a = batch.actions(i);
    const T delta = nets.targets(i) - nets.q_eval(a, i);
    td_errors(i) = static_cast<double>(delta);
    const T w = static_cast<T>(batch.weights(i));
    loss += static_cast<double>(w * delta * delta);
    const T g = T(-2) * w * delta * scale;
    if (!dueling_) {
      out_grad(a, i) = g;
      continue;
    }
    // dQ_a/dV = 1 and dQ_a/dA_b = [a == b] - 1/|A|.
    const T shared = g / static_cast<T>(actions_);
    for (int b = 0; b < actions_; ++b) out_grad(b, i) = (b == a ? g : T(0)) - shared;
    out_grad(actions_, i) = g;
  }
  nets.eval.backwardPanel(ws.input, n, ws, nets.grad);
  // docs/paper-mapping.md §11: a Gaussian prior centred on the parent stage's weights.
  if (nets.anchor.size() == nets.grad.size())
    nets.grad += static_cast<T>(2.0 * transfer_l2_) * (nets.eval.parameters() - nets.anchor);
  nets.optimizer.step(nets.eval.parameters(), nets.grad);

  ++learn_calls_;
  if (learn_calls_ % target_update_period_ == 0) nets.target.parameters() = nets.eval.parameters();
  return {loss * (1.0 / n)};
}

const std::vector<int>& DoubleBpQ::sizes() const {
  return visit([](const auto& nets) -> const std::vector<int>& { return nets.eval.sizes(); });
}
Activation DoubleBpQ::activation() const {
  return visit([](const auto& nets) { return nets.eval.activation(); });
}
std::size_t DoubleBpQ::parameterCount() const {
  return visit([](const auto& nets) { return nets.eval.parameterCount(); });
}

const Mlp& DoubleBpQ::evalNetwork() const {
  if (!f64_) throw std::logic_error("double_bp_q: evalNetwork() is the float64 network");
  return f64_->eval;
}
const Mlp& DoubleBpQ::targetNetwork() const {
  if (!f64_) throw std::logic_error("double_bp_q: targetNetwork() is the float64 network");
  return f64_->target;
}
Eigen::VectorXd DoubleBpQ::evalParameters() const {
  return visit([](const auto& nets) -> Eigen::VectorXd {
    return nets.eval.parameters().template cast<double>();
  });
}
Eigen::VectorXd DoubleBpQ::targetParameters() const {
  return visit([](const auto& nets) -> Eigen::VectorXd {
    return nets.target.parameters().template cast<double>();
  });
}

std::string DoubleBpQ::architecture() const {
  std::string s;
  for (int size : sizes()) s += (s.empty() ? "" : ",") + std::to_string(size);
  return s;
}

void DoubleBpQ::save(const std::string& path) const {
  WeightsFile file;
  file.metadata = {{"plugin", kPluginName},
                   {"layers", architecture()},
                   {"activation", toString(activation())},
                   {"dueling", dueling_ ? "true" : "false"},
                   {"learn_calls", std::to_string(learn_calls_)}};
  const Eigen::VectorXd e = evalParameters(), t = targetParameters();
  file.values.assign(e.data(), e.data() + e.size());
  file.values.insert(file.values.end(), t.data(), t.data() + t.size());
  writeWeightsFile(path, file);
}

void DoubleBpQ::load(const std::string& path) {
  const WeightsFile file = readWeightsFile(path);
  expectMetadata(file, path, "plugin", kPluginName);
  expectMetadata(file, path, "layers", architecture());
  expectMetadata(file, path, "activation", toString(activation()));
  expectMetadata(file, path, "dueling", dueling_ ? "true" : "false");
  const auto count = parameterCount();
  if (file.values.size() != 2 * count)
    throw FileFormatError(path + ": expected " + std::to_string(2 * count) + " parameters, found " +
                          std::to_string(file.values.size()));
  // Resuming keeps the schedule where it was (transferFrom restarts it).
  const std::int64_t calls = metadataCount(file, path, "learn_calls", learn_calls_);
  visit([&](auto& nets) {
    using T = typename std::decay_t<decltype(nets.eval.parameters())>::Scalar;
    nets.eval.parameters() = fromDouble<T>(file.values.data(), count);
    nets.target.parameters() = fromDouble<T>(file.values.data() + count, count);
    nets.optimizer.reset();
  });
  learn_calls_ = calls;
}

void DoubleBpQ::transferFrom(const std::string& path) {
  load(path);
  // A new stage starts its own schedule from its parent's weights (Figure 5).
  visit([&](auto& nets) {
    nets.target.parameters() = nets.eval.parameters();
    if (transfer_l2_ > 0.0) nets.anchor = nets.eval.parameters();
  });
  learn_calls_ = 0;
}

}  // namespace qplan::plugins
