#pragma once
// Paper eq. 8 (notes §3).
namespace qplan::plugins {

struct RewardConfig {
  double r_target = 10.0;
  double r_obstacle = -10.0;
  double r_dead_end = -10.0;  // reaching a state with no legal action
  double mu = 1.0;
  double eta = 3.0;
};

/// Reward of an ordinary step: (D_before − D_now)/(μ·D_now) + (d_now − d_before)/η.
/// D: distance to the goal (> 0 here: reaching it is r_target); d: smallest
/// obstacle reading, "none" counted as range + 1.
inline double shapingReward(const RewardConfig& c, double goal_before, double goal_now,
                            double obstacle_before, double obstacle_now) {
  return (goal_before - goal_now) / (c.mu * goal_now) + (obstacle_now - obstacle_before) / c.eta;
}

}  // namespace qplan::plugins
