// Crowd: the agents and walls of one world, stepped together. Finds each
// agent's neighbours and walls through the grids and hands them to its model
// (models.hpp). docs/crowd.md, "Motion models".
#include "qplan/crowd/crowd.hpp"

#include <limits>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "models.hpp"

namespace qplan::crowd {
namespace {

/// Agents per grid cell at the mean density: the nearest-neighbour search
/// reads a few cells around each agent (perf/bench_crowd.cpp measures it).
constexpr double kCellAgents = 2.0;

void requireStep(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("crowd: the time step must be positive and finite, got " +
                                std::to_string(dt));
  }
}

}  // namespace

const char* toString(MotionModel model) {
  switch (model) {
    case MotionModel::Linear:
      return "linear";
    case MotionModel::Orca:
      return "orca";
    case MotionModel::SocialForce:
      return "social_force";
  }
  return "unknown";
}

bool parseMotionModel(const std::string& name, MotionModel& out) {
  for (MotionModel model : {MotionModel::Linear, MotionModel::Orca, MotionModel::SocialForce}) {
    if (name == toString(model)) {
      out = model;
      return true;
    }
  }
  return false;
}

Vec2 preferredVelocity(const Agent& agent, double dt) {
  requireStep(dt);
  const Vec2 to_goal = agent.goal - agent.position;
  const double distance = to_goal.norm();
  if (!(distance > 0.0)) return Vec2::Zero();
  const double speed = std::min(agent.preferred_speed, distance / dt);
  return detail::clampSpeed(to_goal * (speed / distance), agent.preferred_speed);
}

Crowd::Crowd(const OrcaParams& orca, const SocialForceParams& social_force)
    : orca_(orca), social_force_(social_force) {}

void Crowd::setWalls(std::vector<Box> walls) {
  walls_ = std::move(walls);
  // Cells about as large as the walls, at least a metre.
  double extent = 0.0;
  for (const Box& b : walls_) extent += std::max(b.max.x() - b.min.x(), b.max.y() - b.min.y());
  const double cell = walls_.empty() ? 1.0 : extent / static_cast<double>(walls_.size());
  wall_grid_.build(walls_, std::max(cell, 1.0));
}

void Crowd::indexAgents() const {
  const std::size_t n = agents_.size();
  // The largest sizes the scratch can reach, so that a step allocates only
  // when the crowd or the walls grew.
  visible_.reserve(n);
  scratch_points_.reserve(n);
  scratch_neighbors_.reserve(n + 1);
  scratch_walls_.reserve(walls_.size());
  scratch_lines_.reserve(walls_.size() + n);
  scratch_projected_.reserve(walls_.size() + n);
  visible_.clear();
  scratch_points_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!agents_[i].visible) continue;
    visible_.push_back(static_cast<int>(i));
    scratch_points_.push_back(agents_[i].position);
  }
  if (scratch_points_.empty()) {
    agent_grid_.build(scratch_points_, 1.0);
    return;
  }
  // Cells of about the mean spacing of the agents over their bounding box
  // (plus a metre each way, so that agents on a line give a non-zero area).
  Vec2 lo = scratch_points_[0], hi = scratch_points_[0];
  for (const Vec2& p : scratch_points_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 extent = hi - lo + Vec2(1.0, 1.0);
  double cell = std::sqrt(kCellAgents * extent.x() * extent.y() /
                          static_cast<double>(scratch_points_.size()));
  if (!std::isfinite(cell)) cell = 1.0;  // build() names the non-finite position
  agent_grid_.build(scratch_points_, std::max(cell, 0.25));
}

void Crowd::gatherNeighbors(int self, double radius, int max_count) const {
  std::vector<int>& found = scratch_neighbors_;
  const Agent& agent = agents_[static_cast<std::size_t>(self)];
  // Grid indices to agent indices (an increasing map: orders are kept).
  const auto toAgents = [&] {
    for (int& i : found) i = visible_[static_cast<std::size_t>(i)];
  };
  const auto removeSelf = [&] {
    found.erase(std::remove(found.begin(), found.end(), self), found.end());
  };
  if (max_count < 0) {
    agent_grid_.query(agent.position, radius, found);
    toAgents();
    if (agent.visible) removeSelf();
    return;
  }
  // A visible agent finds itself first (or among others on its very spot):
  // ask for one more and drop it.
  agent_grid_.nearest(agent.position, radius, max_count + (agent.visible ? 1 : 0), found);
  toAgents();
  if (agent.visible) {
    removeSelf();
    if (found.size() > static_cast<std::size_t>(max_count)) found.pop_back();
  }
}

Vec2 Crowd::chooseVelocity(int self, MotionModel model, double dt, double sensing_range) const {
  const Agent& agent = agents_[static_cast<std::size_t>(self)];
  // Drops the gathered neighbours whose surface is farther than sensing_range.
  const auto sensed = [&] {
    if (!(sensing_range < std::numeric_limits<double>::infinity())) return;
    std::size_t kept = 0;
    for (const int j : scratch_neighbors_) {
      const Agent& other = agents_[static_cast<std::size_t>(j)];
      if ((other.position - agent.position).norm() - other.radius - agent.radius <= sensing_range)
        scratch_neighbors_[kept++] = j;
    }
    scratch_neighbors_.resize(kept);
  };
  const Vec2 preferred = preferredVelocity(agent, dt);
  switch (model) {
    case MotionModel::Linear:
      return preferred;
    case MotionModel::Orca: {
      gatherNeighbors(self, orca_.neighbor_distance, std::max(orca_.max_neighbors, 0));
      sensed();
      // Walls the agent can reach within the obstacle time horizon.
      const double reach =
          orca_.time_horizon_obstacles * speedLimit(agent) + agent.radius + orca_.radius_margin;
      wall_grid_.query(agent.position, reach, scratch_walls_);
      const detail::ModelInput input{agents_, self,          preferred, dt, scratch_neighbors_,
                                     walls_,  scratch_walls_};
      return detail::orcaVelocity(input, orca_, scratch_lines_, scratch_projected_);
    }
    case MotionModel::SocialForce: {
      gatherNeighbors(self, social_force_.neighbor_distance, -1);
      sensed();
      wall_grid_.query(agent.position, social_force_.neighbor_distance, scratch_walls_);
      const detail::ModelInput input{agents_, self,          preferred, dt, scratch_neighbors_,
                                     walls_,  scratch_walls_};
      return detail::socialForceVelocity(input, social_force_);
    }
  }
  return preferred;
}

void Crowd::step(double dt) {
  requireStep(dt);
  const std::size_t n = agents_.size();
  new_velocities_.resize(n);
  indexAgents();
  // Every new velocity from the state at the start of the step, then move.
  for (std::size_t i = 0; i < n; ++i) {
    if (agents_[i].controlled) {
      new_velocities_[i] = chooseVelocity(static_cast<int>(i), agents_[i].model, dt,
                                          std::numeric_limits<double>::infinity());
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!agents_[i].controlled) continue;
    agents_[i].velocity = new_velocities_[i];
    agents_[i].position += new_velocities_[i] * dt;
  }
}

Vec2 Crowd::velocityFor(int self, MotionModel model, double dt, double sensing_range) const {
  requireStep(dt);
  if (self < 0 || static_cast<std::size_t>(self) >= agents_.size()) {
    throw std::out_of_range("crowd: velocityFor(" + std::to_string(self) + ") with " +
                            std::to_string(agents_.size()) + " agents");
  }
  indexAgents();
  return chooseVelocity(self, model, dt, sensing_range);
}

}  // namespace qplan::crowd
