#pragma once
// Learner: the learning side of a Policy, a side interface as
// GridEpisodeSource is for environments. A policy that learns derives from
// both Policy and Learner; the trainer finds it with learnerOf(). A policy
// that is not a Learner (a scripted or classical controller, a policy
// trained elsewhere) is never trained and is evaluated like any other.
//
// Cross-.so contract: Learner's key function (its destructor) is defined in
// libqplan_core, so dynamic_cast from a plugin's Policy works under
// RTLD_LOCAL. Not thread safe (as Policy).
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "qplan/types.hpp"

namespace qplan {

class Policy;

/// What a learner needs and offers, set by field name as OMPL sets
/// PlannerSpecs: `LearnerSpecs s; s.uses_replay = false; return s;`.
struct LearnerSpecs {
  /// Learns from batches sampled from a replay buffer; false: from the
  /// latest transition alone (a batch of one), and the run has no replay.
  bool uses_replay = true;
  /// Honours Batch::weights (prioritised replay's importance weights).
  bool uses_importance_weights = false;
  /// Initial parameters are drawn from PolicyContext::seed. False for
  /// learners that start from a constant (tabular Q); their seed drives
  /// learning only.
  bool random_initialisation = true;
  /// saveCheckpoint()/loadCheckpoint() hold the complete learning state, so a
  /// run resumed from a checkpoint continues bit for bit (`qplan train
  /// --resume`). False: the run cannot checkpoint or resume.
  bool resumable = false;
};

struct LearnResult {
  double loss = 0.0;  ///< weighted mean squared TD error of the batch
};

/// One named value of a learner's progress, e.g. {"exploitation_rate", 0.7}.
/// Names are column names of metrics.csv: 1 to 64 of [a-z0-9_], unique, none
/// of the trainer's own columns (round, learn_calls, env_steps, episodes,
/// eval_success_rate, mean_loss, wall_seconds), the same names in the same
/// order on every call.
struct ProgressValue {
  std::string name;
  double value = 0.0;
};

/// Empty when `names` follow the rule above; otherwise what is wrong with the
/// first that does not. The one check the trainer, `qplan check-plugin` and
/// the checkpoint reader apply.
std::string progressNamesProblem(const std::vector<std::string>& names);

class Learner {
 public:
  virtual ~Learner();

  virtual LearnerSpecs learnerSpecs() const = 0;
  /// One learning call on `batch`; writes the TD error of every sample into
  /// `td_errors` (size batch.size()) for priority updates. Once warmed up on
  /// a batch size it must not allocate. The trainer counts the calls.
  virtual LearnResult learn(const Batch& batch, Eigen::Ref<Eigen::VectorXd> td_errors) = 0;
  /// Appends the learner's schedules as named values to `out` (which the
  /// caller passes empty), written once per round as metrics.csv columns. A learner whose Explore
  /// mode is ε-greedy reports `exploitation_rate`: the probability of the greedy action, in [0, 1]
  /// (qplan check-plugin reads it). Every value must be finite.
  virtual void progress(std::vector<ProgressValue>& out) const = 0;
  /// Initialises from another stage's saved parameters (transfer, a
  /// curriculum's parent stage): optimiser state and schedules start afresh.
  virtual void transferFrom(const std::string& path) = 0;

  /// Resumable learners (learnerSpecs().resumable): the complete learning
  /// state (parameters, optimiser state, step and learn-call counters,
  /// schedules, own RNG streams), e.g. as a qplan/state_file.hpp file.
  /// loadCheckpoint() on an object configured with the same parameters
  /// restores it exactly: every later act()/learn() gives the same results as
  /// the saved object's. The defaults throw PluginError.
  virtual void saveCheckpoint(const std::string& path) const;
  /// Throws FileFormatError naming the file on a file it did not write or
  /// that does not fit its configuration, changing nothing.
  virtual void loadCheckpoint(const std::string& path);
};

/// The Learner side of `policy`, or null when it does not learn.
Learner* learnerOf(Policy& policy);
const Learner* learnerOf(const Policy& policy);

}  // namespace qplan
