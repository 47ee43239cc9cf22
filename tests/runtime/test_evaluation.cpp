// qplan::runtime::evaluate() (qplan/runtime/evaluation.hpp): greedy episodes
// on the tasks taskSeed(stream, run_seed, 0..n-1), every episode counted once
// by its outcome, path metrics over successes only, one dump line per episode,
// and the same report and dump whenever it is run again. On a scripted
// corridor whose episodes the test can tell apart, and on point_world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/environment.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/evaluation.hpp"
#include "qplan/runtime/stats.hpp"
#include "qplan/runtime/task_seeds.hpp"

namespace qplan {
namespace {

using runtime::EvalReport;
using runtime::TaskStream;

/// What the environment itself saw of one finished episode (the truth the
/// report is checked against).
struct EpisodeRecord {
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::Running;
  long steps = 0;
  double path_length = 0.0;
  double optimal_length = 0.0;  // as reported with the optimum asked for
  double optimal_steps = 0.0;
};

/// A corridor: the robot starts in cell 0 and action 1 moves it one cell
/// (kCell map units) forward, action 0 keeps it where it is. The task is a
/// pure function of the seed, and its kind is the seed's index modulo 5:
///   0: the goal 1-4 cells ahead, nothing in the way      -> Success
///   1: a wall before the goal                             -> Collision
///   2: the goal farther than max_steps                    -> Truncated
///   3: no action allowed at the start                     -> Deadlock, no step
///   4: a treadmill (forward leaves the robot in place), so the pose repeats:
///      Deadlock with detect_deadlock, else Truncated at max_steps.
/// On odd indices the optimum it reports is shorter than the corridor (a
/// shortcut the robot does not take), so path ratios are not all 1.
/// Observations: (cell, goal - cell), in bounds.
class Corridor final : public Environment {
 public:
  static constexpr double kCell = 0.5;
  static constexpr int kMaxSteps = 6;

  void configure(Params& /*params*/, PluginPtr<Sensor> /*sensor*/) override {}
  BoxSpace observationSpace() const override {
    BoxSpace b;
    b.low = Eigen::Vector2d(0.0, -20.0);
    b.high = Eigen::Vector2d(20.0, 20.0);
    b.names = {"cell", "to_goal"};
    return b;
  }
  DiscreteSpace actionSpace() const override { return DiscreteSpace{2, {"stay", "forward"}}; }

  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override {
    seeds.push_back(seed);
    deadlock_detection.push_back(options.detect_deadlock);
    detect_deadlock_ = options.detect_deadlock;
    seed_ = seed;
    kind_ = static_cast<int>((seed & 0xFFFFFFFFu) % 5);
    Rng rng(seed);
    goal_ = 1 + static_cast<int>(rng.uniformIndex(4));
    wall_ =
        kind_ == 1 ? static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(goal_))) + 1 : -1;
    if (kind_ == 2) goal_ = kMaxSteps + 3;
    shortcut_ = (seed & 1u) != 0;
    cell_ = 0;
    steps_ = 0;
    moves_ = 0;
    visited_ = {0};
    ResetResult r;
    r.observation = observation();
    r.mask = kind_ == 3 ? ActionMask::fromBits(2, 0) : ActionMask::all(2);
    if (kind_ == 3) finish(Outcome::Deadlock);
    return r;
  }

  StepResult step(int action) override {
    ++steps_;
    StepResult s;
    s.mask = ActionMask::all(2);
    const int next = (action == 1 && kind_ != 4) ? cell_ + 1 : cell_;
    if (next == wall_) {
      s.terminated = true;
      s.outcome = Outcome::Collision;
    } else {
      if (next != cell_) ++moves_;
      cell_ = next;
      if (cell_ == goal_) {
        s.terminated = true;
        s.outcome = Outcome::Success;
      } else if (detect_deadlock_ && !visited_.insert(cell_).second) {
        s.truncated = true;
        s.outcome = Outcome::Deadlock;
      } else if (steps_ >= kMaxSteps) {
        s.truncated = true;
        s.outcome = Outcome::Truncated;
      }
    }
    s.observation = observation();
    if (s.terminated || s.truncated) finish(s.outcome);
    return s;
  }

  EpisodeMetrics episodeMetrics(bool with_optimum) const override {
    optimum_asked.push_back(with_optimum);
    EpisodeMetrics m;
    m.path_length = kCell * moves_;
    if (with_optimum && kind_ != 4) {
      m.optimal_length = optimalLength();
      m.optimal_steps = optimalSteps();
    }
    return m;
  }

  std::vector<std::uint64_t> seeds;         // every reset()'s seed, in order
  std::vector<bool> deadlock_detection;     // every reset()'s detect_deadlock
  mutable std::vector<bool> optimum_asked;  // every episodeMetrics()'s with_optimum
  std::vector<EpisodeRecord> episodes;      // every finished episode

 private:
  Eigen::VectorXd observation() const { return Eigen::Vector2d(cell_, goal_ - cell_); }
  double optimalLength() const { return kCell * goal_ * (shortcut_ ? 0.8 : 1.0); }
  double optimalSteps() const { return shortcut_ && goal_ > 1 ? goal_ - 1 : goal_; }
  void finish(Outcome outcome) {
    episodes.push_back({seed_, outcome, steps_, kCell * moves_, optimalLength(), optimalSteps()});
  }

  std::uint64_t seed_ = 0;
  int kind_ = 0, goal_ = 0, wall_ = -1, cell_ = 0, steps_ = 0, moves_ = 0;
  bool detect_deadlock_ = false, shortcut_ = false;
  std::set<int> visited_;
};

/// Action 1 whenever the mask allows it; records the modes it was asked in.
class Forward final : public Policy {
 public:
  void configure(Params& /*params*/, const PolicyContext& /*context*/) override {}
  PolicySpecs specs() const override {
    PolicySpecs s;
    s.needs_weights = false;
    return s;
  }
  int act(const Eigen::Ref<const Eigen::VectorXd>& /*observation*/, const ActionMask& mask,
          ActMode mode, Rng& /*rng*/) override {
    modes.push_back(mode);
    return mask.allowed(1) ? 1 : mask.nth(0);
  }
  void save(const std::string& /*path*/) const override {}
  void load(const std::string& /*path*/) override {}

  std::vector<ActMode> modes;
};

/// Every field of a report but its wall time.
void expectSameReport(const EvalReport& a, const EvalReport& b) {
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.truncations, b.truncations);
  EXPECT_EQ(a.deadlocks, b.deadlocks);
  EXPECT_EQ(a.success_rate, b.success_rate);
  EXPECT_EQ(a.success_ci95, b.success_ci95);
  EXPECT_EQ(a.path_length_mean, b.path_length_mean);
  EXPECT_EQ(a.path_steps_mean, b.path_steps_mean);
  EXPECT_EQ(a.path_ratio_mean, b.path_ratio_mean);
  EXPECT_EQ(a.path_ratio_max, b.path_ratio_max);
  EXPECT_EQ(a.path_steps_ratio_mean, b.path_steps_ratio_mean);
}

long countOf(const std::vector<EpisodeRecord>& episodes, Outcome outcome) {
  long n = 0;
  for (const auto& e : episodes) n += e.outcome == outcome ? 1 : 0;
  return n;
}

TEST(Evaluate, RunsTheTasksOfItsStreamAndRunSeedInOrderWithDeadlockDetection) {
  Corridor env;
  Forward policy;
  const EvalReport r = runtime::evaluate(env, policy, TaskStream::Test, 42, 25);
  ASSERT_EQ(env.seeds.size(), 25u);
  for (std::uint32_t i = 0; i < 25; ++i)
    EXPECT_EQ(env.seeds[i], runtime::taskSeed(TaskStream::Test, 42, i)) << i;
  for (bool on : env.deadlock_detection) EXPECT_TRUE(on);
  // Greedy only: an evaluation never explores.
  ASSERT_FALSE(policy.modes.empty());
  for (ActMode m : policy.modes) EXPECT_EQ(m, ActMode::Greedy);
  EXPECT_EQ(r.episodes, 25);
  // Another stream or run seed is another, disjoint, task set.
  Corridor curve;
  runtime::evaluate(curve, policy, TaskStream::EvaluationCurve, 42, 25);
  Corridor other_run;
  runtime::evaluate(other_run, policy, TaskStream::Test, 43, 25);
  for (std::uint32_t i = 0; i < 25; ++i) {
    EXPECT_EQ(curve.seeds[i], runtime::taskSeed(TaskStream::EvaluationCurve, 42, i));
    EXPECT_EQ(other_run.seeds[i], runtime::taskSeed(TaskStream::Test, 43, i));
    for (std::uint32_t j = 0; j < 25; ++j) {
      EXPECT_NE(curve.seeds[i], env.seeds[j]);
      EXPECT_NE(other_run.seeds[i], env.seeds[j]);
    }
  }
}

TEST(Evaluate, CountsEveryEpisodeOnceByTheOutcomeTheEnvironmentGave) {
  Corridor env;
  Forward policy;
  const EvalReport r = runtime::evaluate(env, policy, TaskStream::Test, 7, 200);
  ASSERT_EQ(env.episodes.size(), 200u);
  const long successes = countOf(env.episodes, Outcome::Success);
  const long collisions = countOf(env.episodes, Outcome::Collision);
  const long truncations = countOf(env.episodes, Outcome::Truncated);
  const long deadlocks = countOf(env.episodes, Outcome::Deadlock);
  // Every kind of ending occurs (else this test would check less than it says).
  ASSERT_EQ(successes, 40);
  ASSERT_EQ(collisions, 40);
  ASSERT_EQ(truncations, 40);
  ASSERT_EQ(deadlocks, 80);  // 40 blocked starts, 40 treadmills
  EXPECT_EQ(r.episodes, 200);
  EXPECT_EQ(r.successes, successes);
  EXPECT_EQ(r.collisions, collisions);
  EXPECT_EQ(r.truncations, truncations);
  EXPECT_EQ(r.deadlocks, deadlocks);
  EXPECT_EQ(r.success_rate, 40 / 200.0);
  EXPECT_EQ(r.success_ci95, runtime::wilsonInterval95(40, 200));
  // A start that allows no action is a deadlock without a single step.
  for (const auto& e : env.episodes) {
    if ((e.seed & 0xFFFFFFFFu) % 5 == 3) {
      EXPECT_EQ(e.steps, 0) << e.seed;
    }
  }
  // Path metrics are over the successes alone.
  double length = 0, steps = 0, ratio = 0, ratio_max = 0, steps_ratio = 0;
  for (const auto& e : env.episodes) {
    if (e.outcome != Outcome::Success) continue;
    length += e.path_length;
    steps += static_cast<double>(e.steps);
    ratio += e.path_length / e.optimal_length;
    ratio_max = std::max(ratio_max, e.path_length / e.optimal_length);
    steps_ratio += static_cast<double>(e.steps) / e.optimal_steps;
  }
  EXPECT_DOUBLE_EQ(r.path_length_mean, length / 40);
  EXPECT_DOUBLE_EQ(r.path_steps_mean, steps / 40);
  EXPECT_DOUBLE_EQ(r.path_ratio_mean, ratio / 40);
  EXPECT_DOUBLE_EQ(r.path_ratio_max, ratio_max);
  EXPECT_DOUBLE_EQ(r.path_steps_ratio_mean, steps_ratio / 40);
  EXPECT_GT(r.path_length_mean, 0.0);
  EXPECT_DOUBLE_EQ(r.path_ratio_max, 1.25);  // a shortcut not taken
  EXPECT_GT(r.path_ratio_mean, 1.0);
  EXPECT_LT(r.path_ratio_mean, 1.25);
}

TEST(Evaluate, WithoutPathMetricsAsksForNoOptimumAndCountsTheSame) {
  Corridor with, without;
  Forward policy;
  const EvalReport full = runtime::evaluate(with, policy, TaskStream::EvaluationCurve, 3, 50);
  const EvalReport quick =
      runtime::evaluate(without, policy, TaskStream::EvaluationCurve, 3, 50, nullptr, false);
  ASSERT_EQ(without.optimum_asked.size(), 50u);
  for (bool asked : without.optimum_asked) EXPECT_FALSE(asked);
  for (bool asked : with.optimum_asked) EXPECT_TRUE(asked);
  EXPECT_EQ(quick.successes, full.successes);
  EXPECT_EQ(quick.collisions, full.collisions);
  EXPECT_EQ(quick.truncations, full.truncations);
  EXPECT_EQ(quick.deadlocks, full.deadlocks);
  EXPECT_EQ(quick.success_rate, full.success_rate);
  EXPECT_EQ(quick.path_length_mean, full.path_length_mean);
  EXPECT_GT(full.path_ratio_mean, 0.0);
  EXPECT_EQ(quick.path_ratio_mean, 0.0);  // no optimum known
  EXPECT_EQ(quick.path_steps_ratio_mean, 0.0);
}

TEST(Evaluate, DumpsOneLinePerEpisodeWithItsSeedAndOutcome) {
  Corridor env;
  Forward policy;
  std::ostringstream dump;
  const EvalReport r = runtime::evaluate(env, policy, TaskStream::Test, 5, 30, &dump);
  std::istringstream lines(dump.str());
  std::string line;
  std::size_t i = 0;
  std::map<std::string, long> outcomes;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, env.episodes.size());
    const auto j = nlohmann::json::parse(line);
    const EpisodeRecord& e = env.episodes[i++];
    EXPECT_EQ(j.at("seed").get<std::uint64_t>(), e.seed);
    EXPECT_EQ(j.at("outcome").get<std::string>(), toString(e.outcome));
    EXPECT_EQ(j.at("path_length").get<double>(), e.path_length);
    ++outcomes[j.at("outcome").get<std::string>()];
    // Not a grid environment: only what core knows.
    EXPECT_FALSE(j.contains("map")) << line;
  }
  EXPECT_EQ(i, 30u);
  EXPECT_EQ(outcomes["success"], r.successes);
  EXPECT_EQ(outcomes["collision"], r.collisions);
}

TEST(Evaluate, IsTheSameReportAndDumpWhenRunAgain) {
  Corridor env;
  Forward policy;
  std::ostringstream first, second;
  const EvalReport a = runtime::evaluate(env, policy, TaskStream::Test, 9, 60, &first);
  const EvalReport b = runtime::evaluate(env, policy, TaskStream::Test, 9, 60, &second);
  expectSameReport(a, b);
  EXPECT_EQ(first.str(), second.str());
  EXPECT_FALSE(first.str().empty());
}

// ---- point_world, a plugin world that is not a grid ---------------------------

Params pointWorldConfig() {
  return loadConfigFile(std::string(QPLAN_SOURCE_DIR) + "/plugins/point_world/point_world.yaml");
}

TEST(EvaluateOnPointWorld, CountsWhatAGreedyRolloutOfEachTaskGivesAndRepeatsBitForBit) {
  const PluginLoader loader({QPLAN_BUILD_PLUGIN_DIR});
  Params config = pointWorldConfig();
  config.applyOverride("environment.max_steps=9");  // some tasks end truncated
  auto env = runtime::makeEnvironment(loader, config.child("environment"));
  Forward policy;
  std::ostringstream first, second;
  const EvalReport a = runtime::evaluate(*env, policy, TaskStream::Test, 1, 100, &first);
  const EvalReport b = runtime::evaluate(*env, policy, TaskStream::Test, 1, 100, &second);
  expectSameReport(a, b);
  EXPECT_EQ(first.str(), second.str());

  // The same tasks rolled out here, outside evaluate().
  std::map<Outcome, long> expected;
  double length = 0;
  for (std::uint32_t i = 0; i < 100; ++i) {
    ResetResult start = env->reset(runtime::taskSeed(TaskStream::Test, 1, i), ResetOptions{true});
    ASSERT_FALSE(start.mask.none());
    Rng unused(0);
    Eigen::VectorXd obs = start.observation;
    ActionMask mask = start.mask;
    for (;;) {
      const StepResult s = env->step(policy.act(obs, mask, ActMode::Greedy, unused));
      if (s.terminated || s.truncated) {
        ++expected[s.outcome];
        if (s.outcome == Outcome::Success) length += env->episodeMetrics(false).path_length;
        break;
      }
      obs = s.observation;
      mask = s.mask;
    }
  }
  EXPECT_EQ(a.successes, expected[Outcome::Success]);
  EXPECT_EQ(a.collisions, expected[Outcome::Collision]);
  EXPECT_EQ(a.truncations, expected[Outcome::Truncated]);
  EXPECT_EQ(a.deadlocks, 0);  // point_world has no deadlock
  EXPECT_EQ(a.successes + a.collisions + a.truncations, 100);
  // Straight ahead toward the goal succeeds, runs into discs and, within 9
  // steps, does not reach a far goal: all three occur.
  EXPECT_GT(a.successes, 0);
  EXPECT_GT(a.collisions, 0);
  EXPECT_GT(a.truncations, 0);
  EXPECT_DOUBLE_EQ(a.path_length_mean, length / a.successes);
}

}  // namespace
}  // namespace qplan
