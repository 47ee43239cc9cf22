#include "point_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "qplan/errors.hpp"
#include "qplan/normalize.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {

namespace {

constexpr int kPlacementTries = 1000;

double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform01();
}

/// Distance from `p` to the segment a -> b.
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// At least `margin` inside the walls and `margin` away from every disc.
bool clearOf(const DiscWorld& world, const Eigen::Vector2d& p, double margin) {
  if (p.x() < margin || p.y() < margin || p.x() > world.size() - margin ||
      p.y() > world.size() - margin)
    return false;
  for (const Disc& d : world.discs())
    if ((p - d.centre).norm() < d.radius + margin) return false;
  return true;
}

}  // namespace

DiscWorld::DiscWorld(double size, std::vector<Disc> discs, double resolution)
    : size_(size), discs_(std::move(discs)), resolution_(resolution) {}

bool DiscWorld::occupiedAt(const Eigen::Vector2d& point) const {
  if (!(point.x() >= 0.0 && point.y() >= 0.0 && point.x() <= size_ && point.y() <= size_))
    return true;
  for (const Disc& d : discs_)
    if ((point - d.centre).squaredNorm() <= d.radius * d.radius) return true;
  return false;
}

bool DiscWorld::segmentHits(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  if (occupiedAt(a) || occupiedAt(b)) return true;
  for (const Disc& d : discs_)
    if (segmentDistance(d.centre, a, b) <= d.radius) return true;
  return false;
}

PointTask generatePointTask(const PointWorldConfig& c, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Disc> discs;
  for (int i = 0; i < c.obstacles; ++i) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      Disc d;
      d.radius = uniform(rng, c.radius_min, c.radius_max);
      const double lo = d.radius + c.clearance, hi = c.size - d.radius - c.clearance;
      if (lo > hi) break;
      d.centre = {uniform(rng, lo, hi), uniform(rng, lo, hi)};
      const bool apart = std::all_of(discs.begin(), discs.end(), [&](const Disc& o) {
        return (d.centre - o.centre).norm() >= d.radius + o.radius + c.clearance;
      });
      if (apart) {
        discs.push_back(d);
        break;
      }
    }
  }
  PointTask task;
  task.world = DiscWorld(c.size, std::move(discs), c.step);
  auto freePoint = [&](const char* what) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const Eigen::Vector2d p(uniform(rng, 0.0, c.size), uniform(rng, 0.0, c.size));
      if (clearOf(task.world, p, c.step)) return p;
    }
    throw Error(std::string("point_world: no free ") + what + " position for seed " +
                std::to_string(seed) + " (size too small for the obstacles?)");
  };
  const Eigen::Vector2d start = freePoint("start");
  for (int attempt = 0;; ++attempt) {
    if (attempt == kPlacementTries)
      throw Error("point_world: no goal at least min_start_goal_distance from the start for seed " +
                  std::to_string(seed));
    task.goal = freePoint("goal");
    if ((task.goal - start).norm() >= c.min_start_goal_distance) break;
  }
  const Eigen::Vector2d to_goal = task.goal - start;
  task.start = {start.x(), start.y(), std::atan2(to_goal.y(), to_goal.x())};
  return task;
}

void PointWorld::configure(Params& params, PluginPtr<Sensor> sensor) {
  if (!sensor) throw ConfigError(params.location() + ": point_world needs a sensor");
  PointWorldConfig c;
  c.size = params.getDoubleIn("size", 2.0, 1e6, c.size);
  c.obstacles = static_cast<int>(params.getIntIn("obstacles", 0, 1000, c.obstacles));
  c.radius_min = params.getDoubleIn("radius_min", 0.0, 1e6, c.radius_min);
  c.radius_max = params.getDoubleIn("radius_max", 0.0, 1e6, c.radius_max);
  if (c.radius_max < c.radius_min) params.fail("radius_max", "expected radius_max >= radius_min");
  c.clearance = params.getDoubleIn("clearance", 0.0, 1e6, c.clearance);
  c.step = params.getDoubleIn("step", 1e-6, 1e6, c.step);
  c.turn_deg = params.getDoubleIn("turn_deg", 0.0, 180.0, c.turn_deg);
  c.goal_radius = params.getDoubleIn("goal_radius", 1e-6, 1e6, c.goal_radius);
  c.min_start_goal_distance =
      params.getDoubleIn("min_start_goal_distance", 0.0, 1e6, c.min_start_goal_distance);
  if (c.min_start_goal_distance <= c.goal_radius)
    params.fail("min_start_goal_distance",
                "expected more than goal_radius (" + std::to_string(c.goal_radius) + ")");
  c.max_steps = static_cast<int>(params.getIntIn("max_steps", 1, 1000000, c.max_steps));
  Params reward = params.child("reward", true);
  c.r_target = reward.getDoubleIn("r_target", -1e6, 1e6, c.r_target);
  c.r_collision = reward.getDoubleIn("r_collision", -1e6, 1e6, c.r_collision);
  c.progress = reward.getDoubleIn("progress", -1e6, 1e6, c.progress);
  c.step_cost = reward.getDoubleIn("step_cost", -1e6, 1e6, c.step_cost);
  config_ = c;
  sensor_ = std::move(sensor);
  spec_ = sensor_->spec();
  raw_.setZero(spec_.features.dim());
  obs_.setZero(spec_.features.dim());
  clipped_.reset(spec_.features.dim());
  running_ = false;
}

void PointWorld::sense() {
  sensor_->measure(task_.world, pose_, task_.goal, raw_);
  clipped_.record(raw_, spec_.features, pose_);
  normalizeInto(raw_, spec_.features, obs_);
}

ResetResult PointWorld::reset(std::uint64_t seed, const ResetOptions& /*options*/) {
  if (!sensor_) throw std::logic_error("point_world: reset() before configure()");
  task_ = generatePointTask(config_, seed);
  pose_ = task_.start;
  steps_ = 0;
  moves_ = 0;
  running_ = true;
  sense();
  return {obs_, ActionMask::all(kActions)};
}

StepResult PointWorld::step(int action) {
  if (!running_) throw std::logic_error("point_world: step() called without a running episode");
  if (action < 0 || action >= kActions)
    throw std::out_of_range("point_world: action " + std::to_string(action) +
                            " is not in {0, 1, 2}");
  ++steps_;
  StepResult result;
  const double yaw =
      std::remainder(pose_.yaw + (1 - action) * config_.turn_deg * M_PI / 180.0, 2.0 * M_PI);
  const Eigen::Vector2d from(pose_.x, pose_.y);
  const Eigen::Vector2d to = from + config_.step * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  if (task_.world.segmentHits(from, to)) {
    result.reward = config_.r_collision;
    result.terminated = true;
    result.outcome = Outcome::Collision;
  } else {
    const double goal_before = (task_.goal - from).norm();
    pose_ = {to.x(), to.y(), yaw};
    ++moves_;
    sense();
    const double goal_now = (task_.goal - to).norm();
    if (goal_now <= config_.goal_radius) {
      result.reward = config_.r_target;
      result.terminated = true;
      result.outcome = Outcome::Success;
    } else {
      result.reward =
          config_.progress * (goal_before - goal_now) / config_.step - config_.step_cost;
      if (steps_ >= config_.max_steps) {
        result.truncated = true;
        result.outcome = Outcome::Truncated;
      }
    }
  }
  if (result.terminated || result.truncated) running_ = false;
  result.observation = obs_;
  result.mask = ActionMask::all(kActions);
  return result;
}

EpisodeMetrics PointWorld::episodeMetrics(bool with_optimum) const {
  EpisodeMetrics m;
  m.path_length = config_.step * moves_;
  if (!with_optimum) return m;
  const Eigen::Vector2d start(task_.start.x, task_.start.y);
  m.optimal_length = std::max(0.0, (task_.goal - start).norm() - config_.goal_radius);
  // A lower bound: the small tolerance keeps an exact multiple of the step
  // from rounding up to one more step.
  m.optimal_steps = std::ceil(m.optimal_length / config_.step - 1e-9);
  return m;
}

}  // namespace qplan::plugins
