#pragma once
// The two ways to pick one of the actions an ActionMask allows: the
// highest-valued one (a greedy policy) and a uniformly random one (an
// exploring policy, the trainer's roaming steps, the conformance checks).
// Header-only, so a policy plugin compiles it in as it does exploration.hpp.
#include <cstdint>
#include <type_traits>
#include <utility>

#include "qplan/action_mask.hpp"
#include "qplan/rng.hpp"

namespace qplan {

/// The allowed action among 0..n-1 with the highest `value_of(action)`: the
/// first one in index order wins ties (a later action must be strictly
/// greater), and a NaN value never beats an earlier one. -1 when the mask
/// allows none of 0..n-1. `value_of` is called once per allowed action.
template <class ValueOf>
int maskedArgmax(const ActionMask& mask, int n, ValueOf&& value_of) {
  int best = -1;
  std::decay_t<decltype(value_of(0))> best_value{};
  for (int a = 0; a < n; ++a) {
    if (!mask.allowed(a)) continue;
    auto value = value_of(a);
    if (best < 0 || value > best_value) {
      best = a;
      best_value = std::move(value);
    }
  }
  return best;
}

/// A uniformly random allowed action: one draw of rng.uniformIndex(count).
/// Precondition: !mask.none().
inline int randomAllowedAction(const ActionMask& mask, Rng& rng) {
  return mask.nth(static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(mask.count()))));
}

}  // namespace qplan
