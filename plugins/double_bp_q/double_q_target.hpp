#pragma once
// Double-DQN target (paper eq. 13, docs/paper-mapping.md §6):
//   y = r + γ · Q_target(s', argmax_{a allowed} Q_eval(s', a)),  or y = r if s' is terminal.
// Templates over the Eigen expression, so float64 and float32 Q values share them.
#include <Eigen/Core>

#include <vector>

#include "qplan/action_choice.hpp"
#include "qplan/action_mask.hpp"

namespace qplan::plugins {

/// Highest-valued allowed action of a Q column (qplan/action_choice.hpp's
/// rule: lowest index on ties), or -1 if none is allowed.
template <class Derived>
int maskedArgmax(const Eigen::DenseBase<Derived>& q, const ActionMask& mask) {
  using Scalar = typename Derived::Scalar;
  return qplan::maskedArgmax(mask, static_cast<int>(q.size()),
                             [&q](int a) -> Scalar { return q(a); });
}

/// Writes y for the first `n` samples. q_eval_next, q_target_next: actions x n.
/// A sample whose next state allows no action is treated as terminal.
template <class QEval, class QTarget, class Targets>
void doubleQTargets(const Eigen::DenseBase<QEval>& q_eval_next,
                    const Eigen::DenseBase<QTarget>& q_target_next,
                    const Eigen::Ref<const Eigen::VectorXd>& rewards,
                    const Eigen::Ref<const Eigen::VectorXd>& terminated,
                    const std::vector<ActionMask>& next_masks, double gamma, int n,
                    Targets&& targets) {
  using Scalar = typename QEval::Scalar;
  for (int i = 0; i < n; ++i) {
    targets(i) = static_cast<Scalar>(rewards(i));
    if (terminated(i) != 0.0) continue;
    const int a = maskedArgmax(q_eval_next.col(i), next_masks[static_cast<std::size_t>(i)]);
    if (a >= 0) targets(i) += static_cast<Scalar>(gamma) * q_target_next(a, i);
  }
}

}  // namespace qplan::plugins
