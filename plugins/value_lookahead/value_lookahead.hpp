#pragma once
// value_lookahead: a learned state-value network acting by a one-step
// look-ahead, CADRL's and SARL's scheme (Chen et al. 2017, 2019; README.md).
// For every allowed action it asks the crowd world what the step would bring
// if the humans it senses moved on at their current velocities
// (crowd::CrowdWorldSource::predictStep: the reward, whether the episode
// would end, the next observation) and picks the action with the highest
//   reward + discount * V(next observation)   (no V after success or collision),
// discount = gamma^(dt * preferred speed). V is learned by TD(0) from the
// replay buffer's transitions, with a target network.
//
// What it assumes, beyond the observation: the environment's reward, the
// robot's own motion, and the positions and velocities of the humans its
// sensor is handed (as agent_states reports them). It reads its environment
// (PolicySpecs::reads_environment), so the OMPL bridge refuses it.
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/crowd/crowd_world.hpp"
#include "qplan/exploration.hpp"
#include "qplan/learner.hpp"
#include "qplan/nn/mlp.hpp"
#include "qplan/nn/optimizer.hpp"
#include "qplan/policy.hpp"

namespace qplan::plugins {

class ValueLookahead final : public Policy, public Learner {
 public:
  void configure(Params& params, const PolicyContext& context) override;
  PolicySpecs specs() const override {
    PolicySpecs s;
    s.reads_environment = true;
    s.kernel_instruction_set = nn::denseKernelIsa();
    return s;
  }
  LearnerSpecs learnerSpecs() const override {
    LearnerSpecs s;
    s.uses_replay = true;
    s.uses_importance_weights = true;
    s.random_initialisation = true;
    s.resumable = true;
    return s;
  }
  /// Greedy: the look-ahead's best allowed action (the first on a tie).
  /// Explore: a uniformly random allowed action with probability
  /// 1 - exploitationRate(), else the greedy one.
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          ActMode mode, Rng& rng) override;
  /// TD(0) on V: target r + discount * V_target(s') for a transition that did
  /// not terminate, r for one that did; importance-weighted squared error.
  LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) override;
  void progress(std::vector<ProgressValue>& out) const override {
    out.push_back({"exploitation_rate", exploitationRate()});
  }
  double exploitationRate() const { return schedule_.at(learn_calls_); }
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  void transferFrom(const std::string& path) override;
  /// Both networks, the optimiser's state and the learn-call counter.
  void saveCheckpoint(const std::string& path) const override;
  void loadCheckpoint(const std::string& path) override;

  /// V of one observation, from the online network (for tests and tools).
  double value(const Eigen::Ref<const Eigen::VectorXd>& observation);
  /// The per-step discount gamma^(dt * preferred speed).
  double discount() const { return discount_; }

 private:
  std::string architecture() const;

  const crowd::CrowdWorldSource* world_ = nullptr;
  nn::Mlp value_;
  nn::Mlp target_;
  nn::Optimizer optimizer_;
  nn::Mlp::Workspace act_ws_, next_ws_, ws_;
  Eigen::MatrixXd predicted_;  // observation dim x actions: the look-ahead's next observations
  std::vector<crowd::PredictedStep> steps_;
  Eigen::VectorXd targets_, grad_;
  ExploitationSchedule schedule_;
  double gamma_ = 0.9;
  double discount_ = 0.9;
  int target_update_period_ = 50;
  int actions_ = 0;
  std::int64_t learn_calls_ = 0;
};

}  // namespace qplan::plugins
