#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <string>

#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan {

enum class ActMode { Explore, Greedy };

/// What a policy needs and offers, like OMPL's PlannerSpecs.
struct PolicySpecs {
  bool learns = true;                    // learn() does something
  bool uses_replay = true;               // learns from sampled batches (else: latest transition)
  bool uses_importance_weights = false;  // honours Batch::weights
  bool supports_masks = true;            // respects ActionMask in act() and targets
  /// Initial parameters are drawn from PolicyContext::seed. False for
  /// policies that start from a constant (tabular Q); their seed drives
  /// learning only.
  bool random_initialisation = true;
  /// saveCheckpoint()/loadCheckpoint() hold the complete learning state, so a
  /// run resumed from a checkpoint continues bit for bit (`qplan train
  /// --resume`). False (the default for plugins that predate it): the run
  /// cannot checkpoint or resume.
  bool resumable = false;
};

/// What a policy is configured against.
struct PolicyContext {
  BoxSpace observation_space;
  DiscreteSpace action_space;
  std::uint64_t seed = 0;  // for parameter initialisation; derived from the run seed
};

struct LearnResult {
  double loss = 0.0;  // weighted mean squared TD error of the batch
};

/// A discrete-action policy with optional learning. Not thread safe.
class Policy : public PluginBase {
 public:
  static constexpr const char* kKind = "policy";
  ~Policy() override;

  /// Throws ConfigError on a bad parameter.
  virtual void configure(Params& params, const PolicyContext& context) = 0;
  virtual PolicySpecs specs() const = 0;
  /// Chooses an action allowed by `mask`. Precondition: !mask.none().
  /// Explore may draw from `rng`; Greedy never does and is deterministic.
  virtual int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
                  ActMode mode, Rng& rng) = 0;
  /// One learning call on `batch`; writes the TD error of every sample into
  /// `td_errors` (size batch.size()) for priority updates. Once warmed up on a
  /// batch size it must not allocate.
  virtual LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) = 0;
  /// Current probability of choosing the greedy action in Explore mode.
  virtual double exploitationRate() const = 0;
  /// Learning calls so far (drives the epsilon schedule and target copies).
  virtual std::int64_t learnCalls() const = 0;

  /// Versioned, checksummed parameter file. Throws Error/FileFormatError.
  virtual void save(const std::string& path) const = 0;
  /// Loads parameters saved by the same plugin with the same architecture.
  virtual void load(const std::string& path) = 0;
  /// Initialises from another stage's parameters (transfer). Optimiser state
  /// and schedules start afresh; by default that is load().
  virtual void transferFrom(const std::string& path) { load(path); }

  /// Resumable policies (specs().resumable): the complete learning state
  /// (parameters, optimiser state, step and learn-call counters, schedules,
  /// own RNG streams), e.g. as a qplan/state_file.hpp file. loadCheckpoint()
  /// on an object configured with the same parameters restores it exactly:
  /// every later act()/learn() gives the same results as the saved object's.
  /// The defaults throw PluginError: the plugin does not support it.
  virtual void saveCheckpoint(const std::string& path) const;
  /// Throws FileFormatError naming the file on a file it did not write or
  /// that does not fit its configuration, changing nothing.
  virtual void loadCheckpoint(const std::string& path);
};

}  // namespace qplan
