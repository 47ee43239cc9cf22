#pragma once
// Dynamic epsilon-greedy (paper eq. 9, notes §4). As in the tutorial code the
// paper's parameter names come from, "epsilon" is the probability of the
// greedy action: it grows linearly per learning call from start to end.
#include <algorithm>
#include <cstdint>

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

}  // namespace qplan
