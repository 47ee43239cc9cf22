#pragma once
// Double-DQN target (paper eq. 13, docs/paper-mapping.md §6):
//   y = r + γ · Q_target(s', argmax_{a allowed} Q_eval(s', a)),  or y = r if s' is terminal.
#include <Eigen/Core>

#include <limits>
#include <vector>

#include "qplan/action_mask.hpp"

namespace qplan::plugins {

/// Highest-valued allowed action (lowest index on ties), or -1 if none is allowed.
inline int maskedArgmax(const Eigen::Ref<const Eigen::VectorXd>& q, const ActionMask& mask) {
  int best = -1;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < q.size(); ++a)
    if (mask.allowed(a) && (best < 0 || q(a) > best_value)) {
      best = a;
      best_value = q(a);
    }
  return best;
}

/// Writes y for the first `n` samples. q_eval_next, q_target_next: actions x n.
/// A sample whose next state allows no action is treated as terminal.
inline void doubleQTargets(const Eigen::Ref<const Eigen::MatrixXd>& q_eval_next,
                           const Eigen::Ref<const Eigen::MatrixXd>& q_target_next,
                           const Eigen::Ref<const Eigen::VectorXd>& rewards,
                           const Eigen::Ref<const Eigen::VectorXd>& terminated,
                           const std::vector<ActionMask>& next_masks, double gamma, int n,
                           Eigen::Ref<Eigen::VectorXd> targets) {
  for (int i = 0; i < n; ++i) {
    targets(i) = rewards(i);
    if (terminated(i) != 0.0) continue;
    const int a = maskedArgmax(q_eval_next.col(i), next_masks[static_cast<std::size_t>(i)]);
    if (a >= 0) targets(i) += gamma * q_target_next(a, i);
  }
}

}  // namespace qplan::plugins
