#pragma once
// Paper eq. 8 (docs/paper-mapping.md §3).
namespace qplan::plugins {

/// eq8: the paper's shaping. potential: Ng et al.'s potential-based shaping
/// with Φ(s) = −potential_scale·D(s) and Φ = 0 at terminals, which cannot
/// change the optimal policy and so rewards no loop (not in the paper).
enum class ShapingForm { Eq8, Potential };

struct RewardConfig {
  double r_target = 10.0;
  double r_obstacle = -10.0;
  double r_dead_end = -10.0;  // reaching a state with no legal action
  double mu = 1.0;
  double eta = 3.0;
  /// Not in the paper: a cost per unit of path length on every move, which
  /// makes the Euclidean-shortest path the return-maximising one (0 = eq. 8).
  double length_cost = 0.0;
  /// Not in the paper: the cost of one turn in place (actions:
  /// paper3_plus_spin), which moves nothing, so length_cost does not charge
  /// it; without a cost a greedy policy may spin instead of driving.
  double spin_cost = 0.5;
  /// Not in the paper: the cost of stepping into a cell visited before in
  /// the episode (actions: paper3_plus_spin only; default 0), against the
  /// loops a purely local policy falls into in rooms and mazes.
  double revisit_cost = 0.0;
  ShapingForm shaping = ShapingForm::Eq8;
  double potential_scale = 1.0;
  double potential_gamma = 0.95;  // must equal the learner's discount
};

/// Potential-based term γΦ(s') − Φ(s); goal_now < 0 marks a terminal s'.
inline double potentialShaping(const RewardConfig& c, double goal_before, double goal_now) {
  const double phi_before = -c.potential_scale * goal_before;
  const double phi_now = goal_now < 0.0 ? 0.0 : -c.potential_scale * goal_now;
  return c.potential_gamma * phi_now - phi_before;
}

/// Reward of an ordinary step: (D_before − D_now)/(μ·D_now) + (d_now − d_before)/η.
/// D: distance to the goal (> 0 here: reaching it is r_target); d: smallest
/// obstacle reading, "none" counted as range + 1.
inline double shapingReward(const RewardConfig& c, double goal_before, double goal_now,
                            double obstacle_before, double obstacle_now) {
  return (goal_before - goal_now) / (c.mu * goal_now) + (obstacle_now - obstacle_before) / c.eta;
}

}  // namespace qplan::plugins
