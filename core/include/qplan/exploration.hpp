#pragma once
// Dynamic epsilon-greedy (paper eq. 9, docs/paper-mapping.md §4). As in the tutorial code the
// paper's parameter names come from, the paper's "epsilon" is the probability
// of the greedy action: it grows linearly per learning call from start to end.
// qplan calls it greedy_probability; `epsilon` stays accepted as the paper's
// name (docs/paper-mapping.md).
#include <algorithm>
#include <cstdint>

#include "qplan/params.hpp"

namespace qplan {

struct ExploitationSchedule {
  double start = 0.0;                       // epsilon_0
  double end = 0.95;                        // epsilon_end
  double increment_per_learn_call = 0.001;  // epsilon_i

  /// Probability of acting greedily after `learn_calls` learning calls.
  double at(std::int64_t learn_calls) const {
    return std::min(start + increment_per_learn_call * static_cast<double>(learn_calls), end);
  }
};

/// The policy section's key for the schedule, and the paper's name for it.
inline constexpr const char* kGreedyProbabilityKey = "greedy_probability";
inline constexpr const char* kGreedyProbabilityPaperKey = "epsilon";

/// Declares the schedule's paper-name aliases in a policy section (`epsilon`
/// for `greedy_probability`, and inside it `increment` for
/// `increment_per_learn_call`), so that it can be looked up by its
/// canonical key.
inline void declareExploitationAliases(Params& policy_params) {
  policy_params.declareAlias(kGreedyProbabilityPaperKey, kGreedyProbabilityKey);
  if (policy_params.isMap(kGreedyProbabilityKey))
    policy_params.child(kGreedyProbabilityKey)
        .declareAlias("increment", "increment_per_learn_call");
}

/// Reads a policy's `greedy_probability: {start, end,
/// increment_per_learn_call}` section (paper name `epsilon: {start, end,
/// increment}`; created with the defaults above when missing), so every
/// policy plugin shares its keys and meaning. Throws ConfigError when
/// end < start.
inline ExploitationSchedule readExploitationSchedule(Params& policy_params) {
  ExploitationSchedule schedule;
  declareExploitationAliases(policy_params);
  Params greedy = policy_params.child(kGreedyProbabilityKey, true);
  schedule.start = greedy.getDoubleIn("start", 0.0, 1.0, schedule.start);
  schedule.end = greedy.getDoubleIn("end", 0.0, 1.0, schedule.end);
  schedule.increment_per_learn_call =
      greedy.getDoubleIn("increment_per_learn_call", 0.0, 1.0, schedule.increment_per_learn_call);
  if (schedule.end < schedule.start)
    greedy.fail("end", "must be >= start (the probability of the greedy action grows)");
  return schedule;
}

}  // namespace qplan
