#include "dwa_robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "qplan/crowd/wall_index.hpp"

namespace qplan::plugins {

void DwaRobotPolicy::configure(Params& params, const PolicyContext& context) {
  w_.horizon = params.getDoubleIn("horizon", 1e-3, 60.0, w_.horizon);
  w_.goal = params.getDoubleIn("goal_weight", 0.0, 1e6, w_.goal);
  w_.clearance = params.getDoubleIn("clearance_weight", 0.0, 1e6, w_.clearance);
  w_.clearance_cap = params.getDoubleIn("clearance_cap", 1e-3, 1e6, w_.clearance_cap);
  w_.speed = params.getDoubleIn("speed_weight", 0.0, 1e6, w_.speed);
  attach(params, context);
}

int DwaRobotPolicy::act(const Eigen::Ref<const Eigen::VectorXd>& /*observation*/,
                        const ActionMask& mask, ActMode /*mode*/, Rng& /*rng*/) {
  const crowd::CrowdWorldSource& w = world();
  const auto& agents = w.crowd().agents();
  const auto& self = agents[static_cast<std::size_t>(w.robotIndex())];
  const crowd::RobotModel& robot = w.robotModel();
  const double dt = w.dt();
  const int steps = std::max(1, static_cast<int>(std::ceil(w_.horizon / dt - 1e-9)));
  const double goal_now = (self.goal - self.position).norm();
  const auto& walls = w.crowd().walls();
  const auto same_box = [](const crowd::Box& a, const crowd::Box& b) {
    return a.min == b.min && a.max == b.max;
  };
  if (walls.size() != walls_.walls().size() ||
      !std::equal(walls.begin(), walls.end(), walls_.walls().begin(), same_box))
    walls_ = crowd::WallIndex(walls, 2.0);
  // Walls farther than this from a step's segment change neither the contact
  // test nor the clearance score (which caps at clearance_cap): the same
  // result as testing every wall, for a fraction of the work on maps.
  const double wall_search = w_.clearance_cap + robot.radius;
  int best = -1, latest = -1;
  double best_score = -std::numeric_limits<double>::infinity();
  double latest_contact = -1.0;
  for (int a = 0; a < static_cast<int>(w.actions().size()); ++a) {
    if (!mask.allowed(a)) continue;
    const crowd::RobotCommand& command = w.actions()[static_cast<std::size_t>(a)];
    Pose2D pose = w.robotPose();
    double separation = std::numeric_limits<double>::infinity();
    double contact = std::numeric_limits<double>::infinity();  // time of first contact
    bool reached = false;
    int k = 0;
    for (; k < steps && !reached; ++k) {
      const crowd::RobotMotion m = crowd::applyCommand(robot, pose, command, dt);
      const crowd::Vec2 from(pose.x, pose.y), to(m.pose.x, m.pose.y);
      for (std::size_t i = 0; i < agents.size(); ++i) {
        if (static_cast<int>(i) == w.robotIndex()) continue;
        const crowd::Vec2 h0 = agents[i].position + k * dt * agents[i].velocity;
        const crowd::Vec2 h1 = h0 + dt * agents[i].velocity;
        separation = std::min(
            separation, crowd::closestApproach(from, to, h0, h1) - robot.radius - agents[i].radius);
      }
      int near_wall = -1;  // none within wall_search: no wall counts (as if all were tested)
      const double wall_distance = walls_.segmentDistance(from, to, wall_search, &near_wall);
      if (near_wall >= 0) separation = std::min(separation, wall_distance - robot.radius);
      if (separation < 0.0) {
        contact = k * dt;
        break;
      }
      pose = m.pose;
      reached = (self.goal - to).norm() < w.crowdEpisode().goal_tolerance;
    }
    if (contact < std::numeric_limits<double>::infinity()) {
      if (contact > latest_contact) {
        latest_contact = contact;
        latest = a;
      }
      continue;
    }
    const double travelled = robot.preferred_speed * w_.horizon;
    const double goal_end = (self.goal - crowd::Vec2(pose.x, pose.y)).norm();
    const double progress = reached ? 1.0 + (steps - k) / static_cast<double>(steps)
                                    : (goal_now - goal_end) / travelled;
    const double clearance = std::min(separation, w_.clearance_cap) / w_.clearance_cap;
    const double score = w_.goal * progress + w_.clearance * clearance +
                         w_.speed * command.speed / robot.preferred_speed;
    if (score > best_score) {
      best_score = score;
      best = a;
    }
  }
  if (best >= 0) return best;
  return latest >= 0 ? latest : mask.nth(0);
}

}  // namespace qplan::plugins
