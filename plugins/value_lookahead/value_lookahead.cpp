#include "value_lookahead.hpp"

#include <cmath>
#include <stdexcept>

#include "qplan/action_choice.hpp"
#include "qplan/errors.hpp"
#include "qplan/memory_budget.hpp"
#include "qplan/state_file.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "value_lookahead";
}  // namespace

void ValueLookahead::configure(Params& params, const PolicyContext& context) {
  std::vector<int> sizes{context.observation_space.dim()};
  for (auto h : params.getIntList("hidden", {150, 100, 100})) {  // CrowdNav's value network
    if (h <= 0 || h > 4096) params.fail("hidden", "layer sizes must be in [1, 4096]");
    sizes.push_back(static_cast<int>(h));
  }
  sizes.push_back(1);
  nn::Activation activation{};
  try {
    activation = nn::parseActivation(params.getString("activation", "relu"));
  } catch (const std::invalid_argument& e) {
    params.fail("activation", e.what());
  }
  nn::OptimizerConfig opt;
  try {
    opt.kind = nn::parseOptimizer(params.getString("optimizer", "adam"));
  } catch (const std::invalid_argument& e) {
    params.fail("optimizer", e.what());
  }
  opt.learning_rate = params.getDoubleIn("lr", 1e-12, 10.0, 0.001);
  opt.grad_clip_norm = params.getDoubleIn("grad_clip_norm", 0.0, 1e9, 0.0);
  gamma_ = params.getDoubleIn("gamma", 0.0, 1.0, 0.9);
  target_update_period_ =
      static_cast<int>(params.getIntIn("target_update_period", 1, 100000000, 50));
  schedule_ = readExploitationSchedule(params);

  double parameters = 0.0;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i)
    parameters += (static_cast<double>(sizes[i]) + 1.0) * static_cast<double>(sizes[i + 1]);
  requireMemory(params, "hidden", sizeof(double) * 5.0 * parameters,
                "a value network of " + std::to_string(static_cast<long long>(parameters)) +
                    " parameters (two copies, gradient and optimiser state)");

  // Last, so that a bad key is reported before a missing crowd world.
  world_ = &crowd::requireCrowdWorld(params, context, kPluginName);
  actions_ = context.action_space.n;
  if (static_cast<std::size_t>(actions_) != world_->actions().size())
    throw ConfigError(params.location() + ": " + params.path() + ": the action space has " +
                      std::to_string(actions_) + " actions, the crowd world " +
                      std::to_string(world_->actions().size()));
  discount_ = std::pow(gamma_, world_->dt() * world_->robotModel().preferred_speed);

  value_ = nn::Mlp(sizes, activation);
  Rng init(context.seed);
  value_.initialize(init);
  target_ = value_;
  optimizer_ = nn::Optimizer(opt, static_cast<Eigen::Index>(value_.parameterCount()));
  grad_.setZero(static_cast<Eigen::Index>(value_.parameterCount()));
  value_.reserve(act_ws_, actions_);
  predicted_.setZero(sizes.front(), actions_);
  steps_.assign(static_cast<std::size_t>(actions_), {});
  learn_calls_ = 0;
}

int ValueLookahead::act(const Eigen::Ref<const Eigen::VectorXd>& /*observation*/,
                        const ActionMask& mask, ActMode mode, Rng& rng) {
  if (mask.none()) throw std::logic_error("value_lookahead: act() called with no legal action");
  if (mode == ActMode::Explore && !rng.bernoulli(exploitationRate()))
    return randomAllowedAction(mask, rng);
  // Predict every allowed action's step, then value all next observations in
  // one batch (a column per action; a masked action's column stays as it was).
  for (int a = 0; a < actions_; ++a)
    if (mask.allowed(a))
      steps_[static_cast<std::size_t>(a)] = world_->predictStep(a, predicted_.col(a));
  value_.forward(predicted_, actions_, act_ws_);
  const auto values = value_.output(act_ws_, actions_);
  return maskedArgmax(mask, actions_, [&](int a) {
    const crowd::PredictedStep& s = steps_[static_cast<std::size_t>(a)];
    return s.reward + (s.terminated ? 0.0 : discount_ * values(0, a));
  });
}

double ValueLookahead::value(const Eigen::Ref<const Eigen::VectorXd>& observation) {
  nn::Mlp::Workspace ws;
  value_.reserve(ws, 1);
  return value_.forwardOne(observation, ws)[0];
}

LearnResult ValueLookahead::learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) {
  const int n = batch.size();
  value_.reserve(ws_, n);  // no work unless the batch or the network changed
  target_.reserve(next_ws_, n);
  if (targets_.size() < n) targets_.setZero(n);
  target_.forward(batch.next_observations, n, next_ws_);
  const auto next_values = target_.output(next_ws_, n);
  for (int i = 0; i < n; ++i)
    targets_(i) =
        batch.rewards(i) + (batch.terminated(i) != 0.0 ? 0.0 : discount_ * next_values(0, i));

  value_.forward(batch.observations, n, ws_);
  const auto values = value_.output(ws_, n);
  auto& out_grad = ws_.delta.back();  // dLoss/doutput, padding columns zero
  out_grad.setZero();
  double loss = 0.0;
  const double scale = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    const double delta = targets_(i) - values(0, i);
    td_errors(i) = delta;
    loss += batch.weights(i) * delta * delta;
    out_grad(0, i) = -2.0 * batch.weights(i) * delta * scale;
  }
  value_.backwardPanel(ws_.input, n, ws_, grad_);
  optimizer_.step(value_.parameters(), grad_);
  ++learn_calls_;
  if (learn_calls_ % target_update_period_ == 0) target_.parameters() = value_.parameters();
  return {loss * scale};
}

std::string ValueLookahead::architecture() const {
  std::string s;
  for (int size : value_.sizes()) s += (s.empty() ? "" : ",") + std::to_string(size);
  return s;
}

void ValueLookahead::save(const std::string& path) const {
  WeightsFile file;
  file.metadata = {{"plugin", kPluginName},
                   {"layers", architecture()},
                   {"activation", toString(value_.activation())},
                   {"learn_calls", std::to_string(learn_calls_)}};
  const auto& v = value_.parameters();
  const auto& t = target_.parameters();
  file.values.assign(v.data(), v.data() + v.size());
  file.values.insert(file.values.end(), t.data(), t.data() + t.size());
  writeWeightsFile(path, file);
}

void ValueLookahead::load(const std::string& path) {
  const WeightsFile file = readWeightsFile(path);
  expectMetadata(file, path, "plugin", kPluginName);
  expectMetadata(file, path, "layers", architecture());
  expectMetadata(file, path, "activation", toString(value_.activation()));
  const auto count = static_cast<Eigen::Index>(value_.parameterCount());
  if (file.values.size() != 2 * static_cast<std::size_t>(count))
    throw FileFormatError(path + ": expected " + std::to_string(2 * count) + " parameters, found " +
                          std::to_string(file.values.size()));
  const std::int64_t calls = metadataCount(file, path, "learn_calls", learn_calls_);
  value_.parameters() = Eigen::Map<const Eigen::VectorXd>(file.values.data(), count);
  target_.parameters() = Eigen::Map<const Eigen::VectorXd>(file.values.data() + count, count);
  optimizer_.reset();
  learn_calls_ = calls;
}

void ValueLookahead::transferFrom(const std::string& path) {
  load(path);
  target_.parameters() = value_.parameters();
  learn_calls_ = 0;  // a new stage starts its own exploration schedule
}

void ValueLookahead::saveCheckpoint(const std::string& path) const {
  StateWriter out(kPluginName);
  out.putString("layers", architecture());
  out.putString("activation", toString(value_.activation()));
  out.putInt("learn_calls", learn_calls_);
  const auto& v = value_.parameters();
  const auto& t = target_.parameters();
  out.putArray("value", v.data(), static_cast<std::size_t>(v.size()));
  out.putArray("target", t.data(), static_cast<std::size_t>(t.size()));
  optimizer_.saveState(out, "optimizer.");
  out.write(path);
}

void ValueLookahead::loadCheckpoint(const std::string& path) {
  const StateReader in(path, kPluginName);
  for (const auto& [key, want] : {std::pair<std::string, std::string>{"layers", architecture()},
                                  {"activation", toString(value_.activation())}})
    if (in.getString(key) != want)
      throw FileFormatError(path + ": checkpoint has " + key + "=" + in.getString(key) +
                            ", but this policy has " + key + "=" + want);
  const std::int64_t calls = in.getInt("learn_calls");
  if (calls < 0) throw FileFormatError(path + ": checkpoint has a negative learn_calls");
  const auto count = value_.parameterCount();
  const auto v = in.getArray("value", count);
  const auto t = in.getArray("target", count);
  nn::Optimizer optimizer = optimizer_;
  optimizer.loadState(in, "optimizer.");
  // Everything read and checked: only now change state.
  const auto n = static_cast<Eigen::Index>(count);
  value_.parameters() = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  target_.parameters() = Eigen::Map<const Eigen::VectorXd>(t.data(), n);
  optimizer_ = std::move(optimizer);
  learn_calls_ = calls;
}

}  // namespace qplan::plugins
