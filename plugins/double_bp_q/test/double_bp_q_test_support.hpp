#pragma once
// Shared helpers of the double_bp_q tests: a 5-feature, 3-action context, a
// configured policy, and a batch with a smooth reward that a small net fits.
#include <memory>

#include "double_bp_q.hpp"

namespace qplan::plugins::dbq_test {

inline PolicyContext context(std::uint64_t seed = 1) {
  PolicyContext c;
  c.observation_space.low = Eigen::VectorXd::Zero(5);
  c.observation_space.high = Eigen::VectorXd::Ones(5);
  c.observation_space.names = {"a", "b", "c", "d", "e"};
  c.action_space = {3, {"a1", "a2", "a3"}};
  c.seed = seed;
  return c;
}

inline std::unique_ptr<DoubleBpQ> makePolicy(Params p = Params("policy"), std::uint64_t seed = 1) {
  auto policy = std::make_unique<DoubleBpQ>();
  policy->configure(p, context(seed));
  return policy;
}

inline Batch makeBatch(int n, std::uint64_t seed, bool terminal) {
  Rng rng(seed);
  Batch b;
  b.resize(5, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 5; ++k) {
      b.observations(k, i) = rng.uniform01();
      b.next_observations(k, i) = rng.uniform01();
    }
    b.actions(i) = static_cast<int>(rng.uniformIndex(3));
    // A smooth target so that a small net can fit it.
    b.rewards(i) = b.observations(0, i) - 0.5 * b.observations(1, i) + 0.3 * b.actions(i);
    b.terminated(i) = terminal ? 1.0 : (i % 3 == 0 ? 1.0 : 0.0);
    b.next_masks[static_cast<std::size_t>(i)] =
        i % 4 == 1 ? ActionMask::fromBits(3, 0b110) : ActionMask::all(3);
    b.weights(i) = 1.0;
    b.indices[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i);
  }
  return b;
}

}  // namespace qplan::plugins::dbq_test
