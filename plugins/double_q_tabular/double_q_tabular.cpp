#include "double_q_tabular.hpp"

#include <cmath>
#include <stdexcept>

#include "qplan/action_choice.hpp"
#include "qplan/errors.hpp"
#include "qplan/weights_file.hpp"

namespace qplan::plugins {

namespace {

constexpr const char* kPluginName = "double_q_tabular";
constexpr std::int64_t kMaxBinsPerDimension = 1'000'000;

/// Default bins. For the paper's 5-value state (d_left, d_front, d_right,
/// goal_distance, goal_bearing): 4 bins per sector reading (one per value
/// 0..3), 8 bins of goal distance (3.75 map units each over D_max = 30) and 9
/// of goal bearing. An odd bearing count gives a bin centred on "goal
/// straight ahead" ([−20°, 20°]), close to the ±22.5° at which a 45° turn
/// starts to pay; with an even count that direction would sit on a bin edge.
/// Any other dimension count: 4 bins per dimension.
std::vector<std::int64_t> defaultBins(int dim) {
  if (dim == 5) return {4, 4, 4, 8, 9};
  return std::vector<std::int64_t>(static_cast<std::size_t>(dim), 4);
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

int DoubleQTabular::binOf(double x, int bins) {
  if (!(x > 0.0)) return 0;  // also NaN
  if (x >= 1.0) return bins - 1;
  const int b = static_cast<int>(std::floor(x * bins));
  return b < bins - 1 ? b : bins - 1;
}

void DoubleQTabular::configure(Params& params, const PolicyContext& context) {
  const int dim = context.observation_space.dim();
  actions_ = context.action_space.n;
  if (actions_ < 1 || actions_ > ActionMask::kMaxActions)
    throw ConfigError(params.location() + ": double_q_tabular needs between 1 and " +
                      std::to_string(ActionMask::kMaxActions) + " actions, the environment has " +
                      std::to_string(actions_));

  const std::vector<std::int64_t> bins = params.getIntList("bins", defaultBins(dim));
  if (static_cast<int>(bins.size()) != dim) {
    std::string what =
        "expected one bin count per observation dimension: " + std::to_string(dim) + " values";
    const auto& names = context.observation_space.names;
    if (static_cast<int>(names.size()) == dim && dim > 0) what += " (" + join(names) + ")";
    what += ", got " + std::to_string(bins.size());
    params.fail("bins", what);
  }
  // Both tables together: 2 · Π bins · actions entries, checked without overflow.
  const std::int64_t per_state = 2 * static_cast<std::int64_t>(actions_);
  std::int64_t states = 1;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    if (bins[k] < 1 || bins[k] > kMaxBinsPerDimension)
      params.fail("bins", "bin counts must be in [1, " + std::to_string(kMaxBinsPerDimension) +
                              "], got " + std::to_string(bins[k]) + " for dimension " +
                              std::to_string(k));
    if (states > kMaxTableEntries / per_state / bins[k])
      params.fail("bins", "the two Q tables would need more than " +
                              std::to_string(kMaxTableEntries) + " entries (" +
                              std::to_string(actions_) +
                              " actions); use fewer bins or a function approximator");
    states *= bins[k];
  }

  lr_ = params.getDoubleIn("lr", 1e-12, 1.0, 0.1);
  gamma_ = params.getDoubleIn("gamma", 0.0, 1.0, 0.95);
  const double initial_q = params.getDoubleIn("initial_q", -1e12, 1e12, 0.0);

  schedule_ = readExploitationSchedule(params);  // double_bp_q's keys and meaning

  bins_.assign(bins.begin(), bins.end());
  states_ = states;
  const auto entries = static_cast<std::size_t>(states_ * actions_);
  a_.assign(entries, initial_q);
  b_.assign(entries, initial_q);
  learn_calls_ = 0;
  coin_.reseed(context.seed);
}

std::int64_t DoubleQTabular::stateIndex(
    const Eigen::Ref<const Eigen::VectorXd>& observation) const {
  if (observation.size() != static_cast<Eigen::Index>(bins_.size()))
    throw std::invalid_argument("double_q_tabular: observation has " +
                                std::to_string(observation.size()) + " values, expected " +
                                std::to_string(bins_.size()));
  std::int64_t s = 0;
  for (std::size_t k = 0; k < bins_.size(); ++k)
    s = s * bins_[k] + binOf(observation(static_cast<Eigen::Index>(k)), bins_[k]);
  return s;
}

double* DoubleQTabular::row(Table table, std::int64_t state) {
  return (table == Table::A ? a_ : b_).data() + state * actions_;
}

double DoubleQTabular::q(Table table, std::int64_t state, int action) const {
  if (state < 0 || state >= states_ || action < 0 || action >= actions_)
    throw std::out_of_range("double_q_tabular: no entry (" + std::to_string(state) + ", " +
                            std::to_string(action) + ")");
  return (table == Table::A ? a_ : b_)[static_cast<std::size_t>(state * actions_ + action)];
}

void DoubleQTabular::setQ(Table table, std::int64_t state, int action, double value) {
  (void)q(table, state, action);  // range check
  row(table, state)[action] = value;
}

int DoubleQTabular::act(const Eigen::Ref<const Eigen::VectorXd>& observation,
                        const ActionMask& mask, ActMode mode, Rng& rng) {
  if (mask.none()) throw std::logic_error("double_q_tabular: act() called with no legal action");
  if (mode == ActMode::Explore && !rng.bernoulli(exploitationRate()))
    return randomAllowedAction(mask, rng);
  const std::int64_t s = stateIndex(observation);
  const double* qa = row(Table::A, s);
  const double* qb = row(Table::B, s);
  const int best = maskedArgmax(mask, actions_, [qa, qb](int a) { return qa[a] + qb[a]; });
  // A mask wider than the action space can leave nothing inside it.
  if (best < 0) throw std::logic_error("double_q_tabular: act() called with no legal action");
  return best;
}

LearnResult DoubleQTabular::learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) {
  const int n = batch.size();
  double loss = 0.0;
  for (int i = 0; i < n; ++i) {
    const int a = batch.actions(i);
    if (a < 0 || a >= actions_)
      throw std::out_of_range("double_q_tabular: sample " + std::to_string(i) + " has action " +
                              std::to_string(a) + ", not in [0, " + std::to_string(actions_) + ")");
    const std::int64_t s = stateIndex(batch.observations.col(i));
    const std::int64_t s_next = stateIndex(batch.next_observations.col(i));
    // van Hasselt (2010): a fair coin picks the table to update; the other
    // one evaluates the updated table's own argmax.
    const bool update_a = coin_.bernoulli(0.5);
    double* updated = row(update_a ? Table::A : Table::B, s);
    const double* chooser = row(update_a ? Table::A : Table::B, s_next);
    const double* evaluator = row(update_a ? Table::B : Table::A, s_next);
    double target = batch.rewards(i);
    if (batch.terminated(i) == 0.0) {
      const int best = maskedArgmax(batch.next_masks[static_cast<std::size_t>(i)], actions_,
                                    [chooser](int b) { return chooser[b]; });
      if (best >= 0) target += gamma_ * evaluator[best];
    }
    const double delta = target - updated[a];
    const double w = batch.weights(i);
    updated[a] += lr_ * w * delta;
    td_errors(i) = delta;
    loss += w * delta * delta;
  }
  ++learn_calls_;
  return {n > 0 ? loss / n : 0.0};
}

std::string DoubleQTabular::binsString() const {
  std::string s;
  for (int b : bins_) s += (s.empty() ? "" : ",") + std::to_string(b);
  return s;
}

void DoubleQTabular::save(const std::string& path) const {
  WeightsFile file;
  file.metadata = {{"plugin", kPluginName},
                   {"bins", binsString()},
                   {"actions", std::to_string(actions_)},
                   {"learn_calls", std::to_string(learn_calls_)}};
  file.values.reserve(a_.size() + b_.size());
  file.values.insert(file.values.end(), a_.begin(), a_.end());
  file.values.insert(file.values.end(), b_.begin(), b_.end());
  writeWeightsFile(path, file);
}

void DoubleQTabular::load(const std::string& path) {
  const WeightsFile file = readWeightsFile(path);
  expectMetadata(file, path, "plugin", kPluginName);
  expectMetadata(file, path, "bins", binsString());
  expectMetadata(file, path, "actions", std::to_string(actions_));
  const std::size_t count = a_.size();
  if (file.values.size() != 2 * count)
    throw FileFormatError(path + ": expected " + std::to_string(2 * count) +
                          " table entries (A then B), found " + std::to_string(file.values.size()));
  const std::int64_t calls = metadataCount(file, path, "learn_calls", learn_calls_);
  // Everything checked: only now replace the tables.
  a_.assign(file.values.begin(), file.values.begin() + static_cast<std::ptrdiff_t>(count));
  b_.assign(file.values.begin() + static_cast<std::ptrdiff_t>(count), file.values.end());
  // Resuming keeps the schedule where it was (transferFrom restarts it).
  learn_calls_ = calls;
}

void DoubleQTabular::transferFrom(const std::string& path) {
  load(path);
  // A new stage starts its own schedule from its parent's tables (Figure 5).
  learn_calls_ = 0;
}

}  // namespace qplan::plugins
