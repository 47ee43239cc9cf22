#include "double_bp_q.hpp"

#include <stdexcept>

#include "double_q_target.hpp"
#include "qplan/errors.hpp"
#include "qplan/memory_budget.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "double_bp_q";
}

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
  anchor_.resize(0);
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
  requireMemory(params, "hidden", sizeof(double) * ((3.0 + moments) * parameters + 3.0 * widths),
                "a network of " + std::to_string(static_cast<long long>(parameters)) +
                    " parameters (two copies, gradient and " + toString(opt.kind) + " state)");

  eval_ = Mlp(sizes, activation);
  Rng init(context.seed);
  eval_.initialize(init);
  target_ = eval_;
  optimizer_ = Optimizer(opt, static_cast<Eigen::Index>(eval_.parameterCount()));
  grad_.setZero(static_cast<Eigen::Index>(eval_.parameterCount()));
  learn_calls_ = 0;
  eval_.reserve(act_ws_, 1);
  q_single_.setZero(actions_);
}

void DoubleBpQ::toQ(const Eigen::Ref<const Eigen::MatrixXd>& raw, int n,
                    Eigen::Ref<Eigen::MatrixXd> q) const {
  if (!dueling_) {
    q.leftCols(n) = raw.leftCols(n);
    return;
  }
  for (int i = 0; i < n; ++i) {
    const auto advantages = raw.col(i).head(actions_);
    q.col(i) = (raw(actions_, i) - advantages.mean()) + advantages.array();
  }
}

void DoubleBpQ::reserve(int batch) {
  if (eval_ws_.max_batch >= batch) return;
  eval_.reserve(eval_ws_, batch);
  eval_.reserve(eval_next_ws_, batch);
  target_.reserve(target_next_ws_, batch);
  targets_.setZero(batch);
  output_grad_.setZero(eval_.outputs(), batch);
  q_eval_next_.setZero(actions_, batch);
  q_target_next_.setZero(actions_, batch);
  q_eval_.setZero(actions_, batch);
  q_grad_.setZero(actions_, batch);
  q_grad_sums_.setZero(batch);
}

Eigen::VectorXd DoubleBpQ::qValues(const Eigen::Ref<const Eigen::VectorXd>& observation) {
  eval_.forward(observation, 1, act_ws_);
  Eigen::MatrixXd q(actions_, 1);
  toQ(eval_.output(act_ws_, 1), 1, q);
  return q.col(0);
}

int DoubleBpQ::act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
                   ActMode mode, Rng& rng) {
  if (mask.none()) throw std::logic_error("double_bp_q: act() called with no legal action");
  if (mode == ActMode::Explore && !rng.bernoulli(exploitationRate()))
    return mask.nth(static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(mask.count()))));
  eval_.forward(observation, 1, act_ws_);
  Eigen::Map<Eigen::MatrixXd> q(q_single_.data(), actions_, 1);
  toQ(eval_.output(act_ws_, 1), 1, q);
  return maskedArgmax(q_single_, mask);
}

LearnResult DoubleBpQ::learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) {
  const int n = batch.size();
  reserve(n);
  eval_.forward(batch.next_observations, n, eval_next_ws_);
  target_.forward(batch.next_observations, n, target_next_ws_);
  toQ(eval_.output(eval_next_ws_, n), n, q_eval_next_);
  toQ(target_.output(target_next_ws_, n), n, q_target_next_);
  doubleQTargets(q_eval_next_.leftCols(n), q_target_next_.leftCols(n), batch.rewards,
                 batch.terminated, batch.next_masks, gamma_, n, targets_);

  eval_.forward(batch.observations, n, eval_ws_);
  toQ(eval_.output(eval_ws_, n), n, q_eval_);
  auto q = q_eval_.leftCols(n);
  auto out_grad = dueling_ ? q_grad_.leftCols(n) : output_grad_.leftCols(n);
  out_grad.setZero();
  double loss = 0.0;
  const double scale = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    const int a = batch.actions(i);
    const double delta = targets_(i) - q(a, i);
    td_errors(i) = delta;
    const double w = batch.weights(i);
    loss += w * delta * delta;
    out_grad(a, i) = -2.0 * w * delta * scale;
  }
  if (dueling_) {
    // dQ_a/dV = 1 and dQ_a/dA_b = [a == b] - 1/|A|.
    auto raw_grad = output_grad_.leftCols(n);
    auto column_sums = q_grad_sums_.head(n);
    column_sums.noalias() = out_grad.colwise().sum().transpose();
    for (int a = 0; a < actions_; ++a)
      raw_grad.row(a) = out_grad.row(a) - column_sums.transpose() / static_cast<double>(actions_);
    raw_grad.row(actions_) = column_sums.transpose();
  }
  eval_.backward(batch.observations, output_grad_.leftCols(n), n, eval_ws_, grad_);
  // docs/paper-mapping.md §11: a Gaussian prior centred on the parent stage's weights.
  if (anchor_.size() == grad_.size())
    grad_ += (2.0 * transfer_l2_) * (eval_.parameters() - anchor_);
  optimizer_.step(eval_.parameters(), grad_);

  ++learn_calls_;
  if (learn_calls_ % target_update_period_ == 0) target_.parameters() = eval_.parameters();
  return {loss * scale};
}

std::string DoubleBpQ::architecture() const {
  std::string s;
  for (int size : eval_.sizes()) s += (s.empty() ? "" : ",") + std::to_string(size);
  return s;
}

void DoubleBpQ::save(const std::string& path) const {
  WeightsFile file;
  file.metadata = {{"plugin", kPluginName},
                   {"layers", architecture()},
                   {"activation", toString(eval_.activation())},
                   {"dueling", dueling_ ? "true" : "false"},
                   {"learn_calls", std::to_string(learn_calls_)}};
  const auto& e = eval_.parameters();
  const auto& t = target_.parameters();
  file.values.assign(e.data(), e.data() + e.size());
  file.values.insert(file.values.end(), t.data(), t.data() + t.size());
  writeWeightsFile(path, file);
}

void DoubleBpQ::load(const std::string& path) {
  const WeightsFile file = readWeightsFile(path);
  expectMetadata(file, path, "plugin", kPluginName);
  expectMetadata(file, path, "layers", architecture());
  expectMetadata(file, path, "activation", toString(eval_.activation()));
  expectMetadata(file, path, "dueling", dueling_ ? "true" : "false");
  const auto count = static_cast<std::size_t>(eval_.parameterCount());
  if (file.values.size() != 2 * count)
    throw FileFormatError(path + ": expected " + std::to_string(2 * count) + " parameters, found " +
                          std::to_string(file.values.size()));
  eval_.parameters() = Eigen::Map<const Eigen::VectorXd>(file.values.data(), count);
  target_.parameters() = Eigen::Map<const Eigen::VectorXd>(file.values.data() + count, count);
  optimizer_.reset();
  // Resuming keeps the schedule where it was (transferFrom restarts it).
  const auto calls = file.metadata.find("learn_calls");
  if (calls != file.metadata.end()) {
    try {
      std::size_t used = 0;
      learn_calls_ = std::stoll(calls->second, &used);
      if (used != calls->second.size() || learn_calls_ < 0) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw FileFormatError(path + ": learn_calls '" + calls->second +
                            "' is not a non-negative integer");
    }
  }
}

void DoubleBpQ::transferFrom(const std::string& path) {
  load(path);
  // A new stage starts its own schedule from its parent's weights (Figure 5).
  target_.parameters() = eval_.parameters();
  learn_calls_ = 0;
  if (transfer_l2_ > 0.0) anchor_ = eval_.parameters();
}

}  // namespace qplan::plugins
