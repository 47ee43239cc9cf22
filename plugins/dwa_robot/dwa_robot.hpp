#pragma once
// dwa_robot: a dynamic window approach over the environment's discrete action
// set (Fox, Burgard & Thrun 1997; the critics of Nav2's DWB), with humans
// predicted at constant velocity (README.md). Each allowed action is held for
// `horizon` seconds from the robot's pose (crowd::applyCommand, step dt);
// a rollout that touches a predicted human or a wall is inadmissible.
// Admissible rollouts are scored
//   goal_weight * progress + clearance_weight * clearance + speed_weight * speed
// with progress = (goal distance now - at the end) / (preferred speed * horizon),
// clearance = min(smallest separation, clearance_cap) / clearance_cap and
// speed = commanded speed / preferred speed; the best one wins (the first on a
// tie). When none is admissible it takes the action whose first contact comes
// latest. Deterministic; no weights.
#include "qplan/crowd/crowd_controller.hpp"
#include "qplan/crowd/wall_index.hpp"

namespace qplan::plugins {

struct DwaWeights {
  double horizon = 1.5;  // s
  double goal = 1.0;
  double clearance = 0.2;
  double clearance_cap = 1.0;  // m
  double speed = 0.05;
};

class DwaRobotPolicy final : public crowd::CrowdController {
 public:
  void configure(Params& params, const PolicyContext& context) override;
  int act(const Eigen::Ref<const Eigen::VectorXd>& observation, const ActionMask& mask,
          ActMode mode, Rng& rng) override;

 protected:
  std::string name() const override { return "dwa_robot"; }

 private:
  DwaWeights w_;
  /// The world's walls, bucketed, so that a rollout step tests only the walls
  /// near it; rebuilt when the walls change. act() is not thread safe.
  crowd::WallIndex walls_;
};

}  // namespace qplan::plugins
