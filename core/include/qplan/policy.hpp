#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <string>

#include "qplan/learner.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan {

class Environment;

enum class ActMode { Explore, Greedy };

/// What a policy needs and offers, set by field name as OMPL sets
/// PlannerSpecs: `PolicySpecs s; s.needs_weights = false; return s;`.
/// Learning capabilities are a Learner's (qplan/learner.hpp).
struct PolicySpecs {
  /// Respects the ActionMask in act() (and, for a learner, in its targets).
  bool supports_masks = true;
  /// Acts from parameters that load() reads (a trained policy): `qplan eval`
  /// needs --weights. False: the configuration alone defines it (a scripted
  /// or classical controller), and `qplan eval` runs it without --weights;
  /// save()/load() may then throw PluginError. (The OMPL bridge's planners
  /// still require weights for every policy.)
  bool needs_weights = true;
  /// The instruction set the policy's numeric kernels are compiled for, and
  /// so run (qplan/instruction_set.hpp: kCompiledInstructionSet in the
  /// kernels' own translation unit), e.g. "avx2"; empty for a policy without
  /// such kernels. Recorded in run.json and bench summaries.
  std::string kernel_instruction_set;
  /// Acts from its environment's state through a side interface of that
  /// environment (e.g. a crowd world's agents or its one-step prediction,
  /// qplan/crowd/crowd_world.hpp), not from the observation alone: a
  /// classical controller, or a learner that looks ahead. The host must
  /// configure it with PolicyContext::environment set to the environment it
  /// acts in, and that environment's spaces; it acts only there. A host
  /// without one (the OMPL bridge) refuses it by this flag; `qplan train`
  /// evaluates such a learner through a second instance configured against
  /// the evaluation environment, with save()/load() copying the weights in,
  /// so save() must hold everything its greedy act() depends on.
  bool reads_environment = false;
};

/// What a policy is configured against.
struct PolicyContext {
  BoxSpace observation_space;
  DiscreteSpace action_space;
  std::uint64_t seed = 0;  // for parameter initialisation; derived from the run seed
  /// The environment the policy will act in, which outlives the policy's use
  /// of it; nullptr when there is none (a conformance check with spaces only).
  /// Only a policy with PolicySpecs::reads_environment may keep and use it,
  /// in act() only, between the environment's reset()/step() calls.
  const Environment* environment = nullptr;
};

/// A discrete-action policy: configure, act, save and load. A policy that
/// learns is also a Learner (qplan/learner.hpp). Not thread safe.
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

  /// Versioned, checksummed parameter file. Throws Error/FileFormatError.
  virtual void save(const std::string& path) const = 0;
  /// Loads parameters saved by the same plugin with the same architecture.
  virtual void load(const std::string& path) = 0;
};

}  // namespace qplan
