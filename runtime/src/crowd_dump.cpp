#include "crowd_dump.hpp"

namespace qplan::runtime {

nlohmann::json crowdEpisodeJson(const crowd::CrowdEpisode& e) {
  nlohmann::json robot{{"radius", e.robot.radius},
                       {"preferred_speed", e.robot.preferred_speed},
                       {"kinematics", crowd::toString(e.robot.kinematics)},
                       {"goal", {e.goal.x(), e.goal.y()}},
                       {"goal_tolerance", e.goal_tolerance}};
  if (e.robot.kinematics == crowd::Kinematics::Unicycle)
    robot["max_rotation"] = e.robot.max_rotation;
  nlohmann::json walls = nlohmann::json::array();
  for (const crowd::Box& b : e.walls) walls.push_back({b.min.x(), b.min.y(), b.max.x(), b.max.y()});
  nlohmann::json humans = nlohmann::json::array();
  for (std::size_t i = 0; i < e.human_radii.size(); ++i)
    humans.push_back({{"radius", e.human_radii[i]}, {"model", crowd::toString(e.human_models[i])}});
  nlohmann::json poses = nlohmann::json::array();
  for (const Pose2D& p : e.robot_poses) poses.push_back({p.x, p.y, p.yaw});
  nlohmann::json velocities = nlohmann::json::array();
  for (const crowd::Vec2& v : e.robot_velocities) velocities.push_back({v.x(), v.y()});
  nlohmann::json positions = nlohmann::json::array();
  const std::size_t n = e.human_radii.size();
  for (std::size_t row = 0; row < e.robot_poses.size(); ++row) {
    nlohmann::json r = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      const crowd::Vec2& p = e.human_positions[row * n + i];
      r.push_back(p.x());
      r.push_back(p.y());
    }
    positions.push_back(std::move(r));
  }
  nlohmann::json collision = nullptr;
  if (e.collision != crowd::CollisionWith::Nothing)
    collision = {{"with", e.collision == crowd::CollisionWith::Human ? "human" : "wall"},
                 {"index", e.collision_index}};
  nlohmann::json out = {{"scenario", e.scenario},
                        {"dt", e.dt},
                        {"time_limit", e.time_limit},
                        {"discomfort_distance", e.discomfort_distance},
                        {"robot", std::move(robot)},
                        {"walls", std::move(walls)},
                        {"humans", std::move(humans)},
                        {"robot_poses", std::move(poses)},
                        {"robot_velocities", std::move(velocities)},
                        {"human_positions", std::move(positions)},
                        {"collision", std::move(collision)}};
  if (!e.human_respawns.empty()) {  // only with humans.respawn_on_arrival
    nlohmann::json respawns = nlohmann::json::array();
    for (const crowd::HumanRespawn& r : e.human_respawns)
      respawns.push_back({r.row, r.human, r.before.x(), r.before.y()});
    out["human_respawns"] = std::move(respawns);
  }
  return out;
}

}  // namespace qplan::runtime
