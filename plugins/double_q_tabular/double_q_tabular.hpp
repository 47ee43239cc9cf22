#pragma once
// Tabular Double Q-learning (van Hasselt 2010): the paper's baseline (docs/paper-mapping.md §7).
//
// State: every observation dimension (already normalised to [0, 1] by the
// environment, paper eq. 4) is cut into `bins[k]` equal bins,
//   bin_k = min(floor(x_k · bins[k]), bins[k] − 1), x clipped to [0, 1],
// and the bins are combined mixed-radix, dimension 0 most significant.
// With sector3's readings d ∈ {0, 1, 2, 3} (normalised 0, 1/3, 2/3, 1) four
// bins map the readings exactly onto 0..3.
//
// Two tables A and B (state × action). Per sample, a fair coin (an Rng seeded
// from PolicyContext::seed) picks the table to update; for A:
//   a* = argmax_{a allowed by next_mask} A(s', a)
//   A(s, a) += lr · w · (r + γ · (1 − terminated) · B(s', a*) − A(s, a))
// and the mirror image for B. A next state that allows no action is treated
// as terminal. Actions are ε-greedy on A + B with the same dynamic schedule
// as double_bp_q (greedy_probability, the paper's epsilon, docs/paper-mapping.md §4).
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/exploration.hpp"
#include "qplan/policy.hpp"

namespace qplan::plugins {

class DoubleQTabular final : public Policy, public Learner {
 public:
  /// Combined size limit of both tables, in entries (8 bytes each).
  static constexpr std::int64_t kMaxTableEntries = 50'000'000;

  enum class Table { A, B };

  void configure(Params& params, const PolicyContext& context) override;
  PolicySpecs specs() const override { return PolicySpecs{}; }  // masks, needs weights
  /// Learns online from the latest transition (batches of one), not from
  /// replay; both tables start at zero, the seed drives the table coin.
  LearnerSpecs learnerSpecs() const override {
    LearnerSpecs s;
    s.uses_replay = false;
    s.uses_importance_weights = true;
    s.random_initialisation = false;
    s.resumable = true;
    return s;
  }
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          ActMode mode, Rng& rng) override;
  LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) override;
  /// {"exploitation_rate", the greedy probability of Explore mode now}.
  void progress(std::vector<ProgressValue>& out) const override {
    out.push_back({"exploitation_rate", exploitationRate()});
  }
  /// The probability of the greedy action in Explore mode.
  double exploitationRate() const { return schedule_.at(learn_calls_); }
  /// Learning calls so far (drive the schedule).
  std::int64_t learnCalls() const { return learn_calls_; }
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  void transferFrom(const std::string& path) override;
  /// Both tables, the learn-call counter (ε schedule) and the table coin's
  /// RNG state (checkpoint.cpp).
  void saveCheckpoint(const std::string& path) const override;
  void loadCheckpoint(const std::string& path) override;

  // ---- inspection (tests and tools)
  /// The bin of one normalised value x among `bins` equal bins of [0, 1].
  static int binOf(double x, int bins);
  /// Mixed-radix state index of a normalised observation.
  std::int64_t stateIndex(const Eigen::Ref<const Eigen::VectorXd>& observation) const;
  const std::vector<int>& bins() const { return bins_; }
  std::int64_t stateCount() const { return states_; }
  int actionCount() const { return actions_; }
  double q(Table table, std::int64_t state, int action) const;
  void setQ(Table table, std::int64_t state, int action, double value);

 private:
  std::string binsString() const;
  double* row(Table table, std::int64_t state);

  std::vector<int> bins_;
  std::int64_t states_ = 0;
  int actions_ = 0;
  std::vector<double> a_;  // states_ × actions_, row-major by state
  std::vector<double> b_;
  ExploitationSchedule schedule_;
  double lr_ = 0.1;
  double gamma_ = 0.95;
  std::int64_t learn_calls_ = 0;
  Rng coin_;  // which table a sample updates
};

}  // namespace qplan::plugins
