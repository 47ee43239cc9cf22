#pragma once
// Dynamic epsilon-greedy (paper eq. 9, notes §4). As in the tutorial code the
// paper's parameter names come from, "epsilon" is the probability of the
// greedy action: it grows linearly per learning call from start to end.
#include <algorithm>
#include <cstdint>

#include "qplan/params.hpp"

namespace qplan {

struct ExploitationSchedule {
  double start = 0.0;        // epsilon_0
  double end = 0.95;         // epsilon_end
  double increment = 0.001;  // epsilon_i, per learning call

  /// Probability of acting greedily after `learn_calls` learning calls.
  double at(std::int64_t learn_calls) const {
    return std::min(start + increment * static_cast<double>(learn_calls), end);
  }
};

/// Reads a policy's `epsilon: {start, end, increment}` section (created with
/// the defaults above when missing), so every policy plugin shares its keys
/// and meaning. Throws ConfigError when end < start.
inline ExploitationSchedule readExploitationSchedule(Params& policy_params) {
  ExploitationSchedule schedule;
  Params eps = policy_params.child("epsilon", true);
  schedule.start = eps.getDoubleIn("start", 0.0, 1.0, schedule.start);
  schedule.end = eps.getDoubleIn("end", 0.0, 1.0, schedule.end);
  schedule.increment = eps.getDoubleIn("increment", 0.0, 1.0, schedule.increment);
  if (schedule.end < schedule.start)
    eps.fail("end", "must be >= epsilon.start (epsilon is the greedy probability)");
  return schedule;
}

}  // namespace qplan
