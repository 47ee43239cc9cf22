#include "crowd_env.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "crowd_env_config.hpp"
#include "crowd_scenarios.hpp"
#include "qplan/errors.hpp"
#include "qplan/normalize.hpp"

namespace qplan::plugins {

namespace {

using crowd::Agent;
using crowd::Vec2;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxLag = 15;      // frames a sensor may look back (crowd_world.hpp)
constexpr int kTaskRedraws = 5;  // derived seeds tried when a task does not fit

Vec2 xy(const Pose2D& p) {
  return {p.x, p.y};
}

/// The outcomes that terminate an episode (the time limit truncates it).
bool endsEpisode(Outcome outcome) {
  return outcome == Outcome::Collision || outcome == Outcome::Success;
}

}  // namespace

/// The WorldQuery the sensor measures through: static walls and the crowd.
class CrowdQuery final : public crowd::CrowdWorldQuery {
 public:
  explicit CrowdQuery(const CrowdEnv::State& s) : s_(s) {}
  bool occupiedAt(const Eigen::Vector2d& point) const override;
  double resolution() const override { return 0.05; }
  const std::vector<Agent>& humans() const override;
  const std::vector<Vec2>& humanPositionsAgo(int lag) const override;
  const Pose2D& robotPoseAgo(int lag) const override;
  const Vec2& robotVelocity() const override;
  const std::vector<crowd::Box>& walls() const override;
  double wallRayDistance(const Vec2& origin, const Vec2& direction, double range) const override;

 private:
  const CrowdEnv::State& s_;
};

struct CrowdEnv::State {
  CrowdEnvConfig config;
  std::vector<crowd::RobotCommand> actions;
  std::vector<std::string> action_names;
  PluginPtr<Sensor> sensor;
  SensorSpec spec;
  crowd::WallIndex walls;
  CrowdArena arena;
  crowd::Crowd crowd;
  std::vector<Agent> humans;  // the crowd's agents 1.., for the sensor
  // The last kMaxLag + 1 frames in a ring, reused so that a step allocates
  // nothing for them: human positions and robot poses, the newest at `newest`.
  std::vector<std::vector<Vec2>> frames = std::vector<std::vector<Vec2>>(kMaxLag + 1);
  std::vector<Pose2D> robot_frames = std::vector<Pose2D>(kMaxLag + 1);
  int frame_count = 0;
  int newest = -1;
  crowd::CrowdEpisode episode;
  CrowdQuery query{*this};
  Rng rng{0};  // the episode's goal changes
  Pose2D pose;
  Vec2 start{0.0, 0.0};
  int steps = 0;
  bool running = false;
  bool configured = false;
  double path_length = 0.0;
  double min_separation = std::numeric_limits<double>::infinity();
  int discomfort_steps = 0;
  Eigen::VectorXd raw, obs;
  ClippedReadings clipped;
  std::vector<Vec2> before;  // human positions at the start of a step
  // predictStep()'s scratch: the humans moved on at constant velocity, and
  // the sensor's reading of that state.
  mutable std::vector<Agent> predicted_humans;
  mutable std::vector<Vec2> predicted_positions;
  mutable Eigen::VectorXd predicted_raw;

  /// The robot's move from `from` to `to` while the humans move from
  /// `humans_before` to their positions in `humans_after` (as many, in the
  /// same order): step()'s collision test
  /// (exact closest approach of the straight motions), outcome and reward.
  struct Judgement {
    Outcome outcome = Outcome::Running;
    double reward = 0.0;
    double separation = std::numeric_limits<double>::infinity();
    int nearest_human = -1;
    int wall = -1;
    bool hit_wall = false;
  };
  Judgement judge(const Vec2& from, const Vec2& to, const std::vector<Vec2>& humans_before,
                  const Agent* humans_after, int steps_after) const {
    const CrowdEnvConfig& c = config;
    Judgement j;
    for (std::size_t i = 0; i < humans_before.size(); ++i) {
      const double d =
          crowd::closestApproach(from, to, humans_before[i], humans_after[i].position) -
          c.robot.radius - humans_after[i].radius;
      if (d < j.separation) {
        j.separation = d;
        j.nearest_human = static_cast<int>(i);
      }
    }
    j.hit_wall =
        !walls.empty() && walls.segmentDistance(from, to, c.robot.radius, &j.wall) < c.robot.radius;
    const double goal_before = (episode.goal - from).norm();
    const double goal_now = (episode.goal - to).norm();
    if (j.separation < 0.0 || j.hit_wall) {
      j.outcome = Outcome::Collision;
      j.reward = c.reward_collision;
    } else if (goal_now < c.goal_tolerance) {
      j.outcome = Outcome::Success;
      j.reward = c.reward_success;
    } else if (steps_after * c.dt >= c.time_limit - 1e-9) {
      j.outcome = Outcome::Truncated;
      j.reward = c.reward_timeout;
    } else {
      j.reward = c.reward_progress * (goal_before - goal_now);
      if (j.separation < c.discomfort_distance)  // CrowdNav's discomfort penalty
        j.reward += (j.separation - c.discomfort_distance) * c.discomfort_penalty_factor * c.dt;
    }
    return j;
  }

  void sense() {
    sensor->measure(query, pose, episode.goal, raw);
    clipped.record(raw, spec.features, pose);
    normalizeInto(raw, spec.features, obs);
  }
  void pushFrame() {
    newest = (newest + 1) % (kMaxLag + 1);
    frame_count = std::min(frame_count + 1, kMaxLag + 1);
    std::vector<Vec2>& positions = frames[static_cast<std::size_t>(newest)];
    positions.clear();
    for (const Agent& h : humans) positions.push_back(h.position);
    robot_frames[static_cast<std::size_t>(newest)] = pose;
    for (const Agent& h : humans) episode.human_positions.push_back(h.position);
    episode.robot_poses.push_back(pose);
  }
  /// The ring slot of the frame `lag` steps ago, clamped to the episode start.
  std::size_t frameAgo(int lag) const {
    const int back = std::clamp(lag, 0, frame_count - 1);
    return static_cast<std::size_t>((newest - back + kMaxLag + 1) % (kMaxLag + 1));
  }
  void syncHumans() {
    const auto& agents = crowd.agents();
    humans.assign(agents.begin() + 1, agents.end());
  }
};

bool CrowdQuery::occupiedAt(const Eigen::Vector2d& point) const {
  return s_.walls.contains(point);
}
const std::vector<Agent>& CrowdQuery::humans() const {
  return s_.humans;
}
const std::vector<Vec2>& CrowdQuery::humanPositionsAgo(int lag) const {
  return s_.frames[s_.frameAgo(lag)];
}
const Pose2D& CrowdQuery::robotPoseAgo(int lag) const {
  return s_.robot_frames[s_.frameAgo(lag)];
}
const Vec2& CrowdQuery::robotVelocity() const {
  return s_.crowd.agents().front().velocity;
}
const std::vector<crowd::Box>& CrowdQuery::walls() const {
  return s_.walls.walls();
}
double CrowdQuery::wallRayDistance(const Vec2& origin, const Vec2& direction, double range) const {
  return s_.walls.rayDistance(origin, direction, range);
}

/// The WorldQuery of predictStep(): the state after the predicted step as
/// the newest frame, the episode's frames before it.
class PredictedQuery final : public crowd::CrowdWorldQuery {
 public:
  PredictedQuery(const CrowdEnv::State& s, const Pose2D& pose, const Vec2& velocity)
      : s_(s), pose_(pose), velocity_(velocity) {}
  bool occupiedAt(const Eigen::Vector2d& point) const override {
    return s_.query.occupiedAt(point);
  }
  double resolution() const override { return s_.query.resolution(); }
  const std::vector<Agent>& humans() const override { return s_.predicted_humans; }
  const std::vector<Vec2>& humanPositionsAgo(int lag) const override {
    return lag <= 0 ? s_.predicted_positions : s_.query.humanPositionsAgo(lag - 1);
  }
  const Pose2D& robotPoseAgo(int lag) const override {
    return lag <= 0 ? pose_ : s_.query.robotPoseAgo(lag - 1);
  }
  const Vec2& robotVelocity() const override { return velocity_; }
  const std::vector<crowd::Box>& walls() const override { return s_.query.walls(); }
  double wallRayDistance(const Vec2& origin, const Vec2& direction, double range) const override {
    return s_.query.wallRayDistance(origin, direction, range);
  }

 private:
  const CrowdEnv::State& s_;
  Pose2D pose_;
  Vec2 velocity_;
};

std::vector<crowd::RobotCommand> crowdActionSet(const CrowdEnvConfig& c) {
  std::vector<crowd::RobotCommand> actions{{0.0, 0.0}};
  const bool holonomic = c.robot.kinematics == crowd::Kinematics::Holonomic;
  for (int j = 0; j < c.heading_samples; ++j) {
    double angle = 0.0;
    if (holonomic)
      angle = 2.0 * M_PI * j / c.heading_samples;
    else if (c.heading_samples > 1)
      angle = -c.robot.max_rotation + 2.0 * c.robot.max_rotation * j / (c.heading_samples - 1);
    for (int i = 0; i < c.speed_samples; ++i) {
      const double speed = (std::exp((i + 1.0) / c.speed_samples) - 1.0) / (std::exp(1.0) - 1.0) *
                           c.robot.preferred_speed;
      actions.push_back({speed, angle});
    }
  }
  return actions;
}

CrowdEnv::CrowdEnv() : s_(std::make_unique<State>()) {}
CrowdEnv::~CrowdEnv() = default;

void CrowdEnv::configure(Params& params, PluginPtr<Sensor> sensor) {
  if (!sensor) throw ConfigError(params.location() + ": crowd_env needs a sensor");
  auto s = std::make_unique<State>();
  CrowdEnvConfig& c = s->config;
  c = readCrowdEnvConfig(params);
  std::vector<crowd::Box> walls = c.walls;
  if (!c.map_path.empty()) {
    Vec2 lo, hi;
    std::vector<crowd::Box> map = mapWalls(c.map_path, &lo, &hi);
    walls.insert(walls.end(), map.begin(), map.end());
    s->arena = {lo, hi};
  } else if (c.scenario == CrowdScenario::SquareCrossing) {
    s->arena = {Vec2(-c.square_width / 2, -c.square_width / 2),
                Vec2(c.square_width / 2, c.square_width / 2)};
  } else {
    s->arena = {Vec2(-c.circle_radius, -c.circle_radius), Vec2(c.circle_radius, c.circle_radius)};
  }
  s->walls = crowd::WallIndex(std::move(walls), 2.0);
  s->crowd = crowd::Crowd(c.orca, c.social_force);
  s->crowd.setWalls(s->walls.walls());
  s->actions = crowdActionSet(c);
  s->action_names.push_back("stop");
  for (std::size_t a = 1; a < s->actions.size(); ++a)
    s->action_names.push_back("speed" + std::to_string((a - 1) % c.speed_samples) + "_heading" +
                              std::to_string((a - 1) / c.speed_samples));
  s->sensor = std::move(sensor);
  s->spec = s->sensor->spec();
  s->raw.setZero(s->spec.features.dim());
  s->obs.setZero(s->spec.features.dim());
  s->clipped.reset(s->spec.features.dim());
  // A trial draw, so that settings no task fits are a ConfigError here, not
  // a failure in the middle of a run.
  Rng trial(0);
  int placed = 0;
  if (!drawCrowdTask(c, s->walls, s->arena, trial, &placed)) {
    const std::string where = c.map_path.empty() ? "the arena" : "map " + c.map_path;
    if (placed < 0)
      params.fail(
          "robot",
          c.robot_placement == RobotPlacement::Antipodal
              ? "the antipodal start (0, -circle_radius) or goal (0, circle_radius) "
                "lies within robot.radius of a wall"
              : "no start and goal at least min_start_goal_distance (" +
                    std::to_string(c.min_start_goal_distance) + ") apart" +
                    (c.scenario == CrowdScenario::MapCrossing ? ", in line of sight," : "") +
                    " fit " +
                    (c.robot_placement_half_width > 0.0
                         ? "the square of robot.placement_half_width (" +
                               std::to_string(c.robot_placement_half_width) + ")"
                         : where));
    params.fail("humans",
                std::to_string(c.humans.count) + " humans do not fit " + where + ": placed " +
                    std::to_string(placed) +
                    " with 1000 tries each (fewer humans or smaller radii" +
                    (c.map_path.empty() ? ", or a larger circle_radius / square_width)" : ")"));
  }
  s->configured = true;
  s_ = std::move(s);
}

BoxSpace CrowdEnv::observationSpace() const {
  return s_->spec.features;
}
DiscreteSpace CrowdEnv::actionSpace() const {
  return {static_cast<int>(s_->actions.size()), s_->action_names};
}

ResetResult CrowdEnv::reset(std::uint64_t seed, const ResetOptions& /*options*/) {
  State& s = *s_;
  if (!s.configured) throw std::logic_error("crowd_env: reset() before configure()");
  const CrowdEnvConfig& c = s.config;
  std::optional<CrowdTask> task;
  int placed = 0;
  for (int redraw = 0; redraw < kTaskRedraws && !task; ++redraw) {
    Rng rng(redraw == 0 ? seed : deriveSeed(seed, static_cast<std::uint64_t>(redraw)));
    task = drawCrowdTask(c, s.walls, s.arena, rng, &placed);
  }
  if (!task)
    throw Error("crowd_env: no task fits for seed " + std::to_string(seed) + " after " +
                std::to_string(kTaskRedraws) + " draws (placed " + std::to_string(placed) +
                " humans)");
  s.rng.reseed(deriveSeed(seed, 0x6f616c73ULL));
  auto& agents = s.crowd.agents();
  agents.clear();
  Agent robot;
  robot.position = xy(task->start);
  robot.goal = task->goal;
  robot.radius = c.robot.radius;
  robot.preferred_speed = c.robot.preferred_speed;
  robot.visible = c.robot_visible;
  robot.controlled = false;
  agents.push_back(robot);
  for (const Agent& h : task->humans) agents.push_back(h);
  s.syncHumans();
  s.pose = task->start;
  s.start = xy(task->start);
  s.steps = 0;
  s.path_length = 0.0;
  s.min_separation = std::numeric_limits<double>::infinity();
  s.discomfort_steps = 0;
  s.frame_count = 0;
  s.newest = -1;
  crowd::CrowdEpisode& e = s.episode;
  e = crowd::CrowdEpisode{};
  e.scenario = c.scenario == CrowdScenario::CircleCrossing   ? "circle_crossing"
               : c.scenario == CrowdScenario::SquareCrossing ? "square_crossing"
                                                             : "map_crossing";
  e.dt = c.dt;
  e.time_limit = c.time_limit;
  e.goal_tolerance = c.goal_tolerance;
  e.discomfort_distance = c.discomfort_distance;
  e.robot = c.robot;
  e.goal = task->goal;
  e.walls = s.walls.walls();
  for (const Agent& h : task->humans) {
    e.human_radii.push_back(h.radius);
    e.human_models.push_back(h.model);
  }
  s.pushFrame();
  s.running = true;
  s.sense();
  return {s.obs, ActionMask::all(static_cast<int>(s.actions.size()))};
}

StepResult CrowdEnv::step(int action) {
  State& s = *s_;
  if (!s.running) throw std::logic_error("crowd_env: step() called without a running episode");
  if (action < 0 || action >= static_cast<int>(s.actions.size()))
    throw std::out_of_range("crowd_env: action " + std::to_string(action) + " is not in [0, " +
                            std::to_string(s.actions.size()) + ")");
  const CrowdEnvConfig& c = s.config;
  const crowd::RobotMotion motion =
      crowd::applyCommand(c.robot, s.pose, s.actions[static_cast<std::size_t>(action)], c.dt);
  auto& agents = s.crowd.agents();
  s.before.clear();
  for (std::size_t i = 1; i < agents.size(); ++i) s.before.push_back(agents[i].position);
  s.crowd.step(c.dt);  // the humans, from the state at the start of the step
  const Vec2 from = xy(s.pose), to = xy(motion.pose);
  const State::Judgement j = s.judge(from, to, s.before, agents.data() + 1, s.steps + 1);
  const double separation = j.separation;
  s.pose = motion.pose;
  agents.front().position = to;
  agents.front().velocity = motion.velocity;
  s.path_length += (to - from).norm();
  ++s.steps;
  s.min_separation = std::min(s.min_separation, separation);
  if (separation < c.discomfort_distance) ++s.discomfort_steps;
  s.episode.robot_velocities.push_back(motion.velocity);

  StepResult r;
  crowd::CrowdEpisode& e = s.episode;
  const double time = s.steps * c.dt;
  r.outcome = j.outcome;
  r.reward = j.reward;
  if (j.outcome == Outcome::Collision) {  // a human first, as the reward's order had it
    e.collision = separation < 0.0 ? crowd::CollisionWith::Human : crowd::CollisionWith::Wall;
    e.collision_index = separation < 0.0 ? j.nearest_human : j.wall;
  }
  r.terminated = endsEpisode(r.outcome);
  r.truncated = r.outcome == Outcome::Truncated;
  e.outcome = r.outcome;
  if (r.terminated || r.truncated) s.running = false;

  // Humans pick new goals: every goal_change_period seconds with
  // goal_change_chance each, then on arrival at the (possibly new) goal, a
  // new goal or a replacement human (CrowdNav++'s random_goal_changing, then
  // end_goal_changing, in crowd_sim_var_num.py's order).
  const HumanSpec& h = c.humans;
  const bool period_due =
      h.goal_change_period > 0.0 && std::floor(time / h.goal_change_period + 1e-9) >
                                        std::floor((time - c.dt) / h.goal_change_period + 1e-9);
  if (period_due && h.goal_change_chance > 0.0)
    for (std::size_t i = 1; i < agents.size(); ++i)
      if (s.rng.bernoulli(h.goal_change_chance))
        agents[i].goal = nextHumanGoal(c, s.walls, s.arena, agents, static_cast<int>(i), s.rng);
  for (std::size_t i = 1; i < agents.size(); ++i) {
    if ((agents[i].goal - agents[i].position).norm() >= agents[i].radius) continue;
    if (h.respawn_on_arrival) {
      const Vec2 before = agents[i].position;
      if (respawnHuman(c, s.walls, s.arena, agents, static_cast<int>(i), s.rng))
        s.episode.human_respawns.push_back({s.steps, static_cast<int>(i) - 1, before});
    } else if (h.goal_change_on_arrival) {
      agents[i].goal = nextHumanGoal(c, s.walls, s.arena, agents, static_cast<int>(i), s.rng);
    }
  }
  s.syncHumans();
  s.pushFrame();
  s.sense();
  r.observation = s.obs;
  r.mask = ActionMask::all(static_cast<int>(s.actions.size()));
  return r;
}

EpisodeMetrics CrowdEnv::episodeMetrics(bool with_optimum) const {
  const State& s = *s_;
  const CrowdEnvConfig& c = s.config;
  EpisodeMetrics m;
  m.path_length = s.path_length;
  const double straight = (s.episode.goal - s.start).norm();
  if (with_optimum) m.optimal_length = std::max(0.0, straight - c.goal_tolerance);
  const double time = s.steps * c.dt;
  const bool any_humans = !s.humans.empty() && s.steps > 0;
  m.named = {
      {"navigation_time", time},
      {"path_length", s.path_length},
      {"min_separation", any_humans ? s.min_separation : kNaN},
      {"discomfort_rate", s.steps > 0 ? static_cast<double>(s.discomfort_steps) / s.steps : kNaN},
      {"time_ratio", straight > 0.0 ? time / (straight / c.robot.preferred_speed) : kNaN},
      {"collision_human", s.episode.collision == crowd::CollisionWith::Human ? 1.0 : 0.0},
      {"collision_wall", s.episode.collision == crowd::CollisionWith::Wall ? 1.0 : 0.0},
  };
  return m;
}

const ClippedReadings* CrowdEnv::clippedReadings() const {
  return &s_->clipped;
}
const crowd::Crowd& CrowdEnv::crowd() const {
  return s_->crowd;
}
const Pose2D& CrowdEnv::robotPose() const {
  return s_->pose;
}
const crowd::RobotModel& CrowdEnv::robotModel() const {
  return s_->config.robot;
}
const std::vector<crowd::RobotCommand>& CrowdEnv::actions() const {
  return s_->actions;
}
double CrowdEnv::dt() const {
  return s_->config.dt;
}
const crowd::CrowdEpisode& CrowdEnv::crowdEpisode() const {
  return s_->episode;
}

crowd::PredictedStep CrowdEnv::predictStep(int action,
                                           Eigen::Ref<Eigen::VectorXd> observation) const {
  const State& s = *s_;
  if (!s.running) throw std::logic_error("crowd_env: predictStep() without a running episode");
  if (action < 0 || action >= static_cast<int>(s.actions.size()))
    throw std::out_of_range("crowd_env: predictStep(" + std::to_string(action) +
                            "): not an action in [0, " + std::to_string(s.actions.size()) + ")");
  if (observation.size() != s.spec.features.dim())
    throw std::invalid_argument(
        "crowd_env: predictStep() into " + std::to_string(observation.size()) +
        " values, the observation has " + std::to_string(s.spec.features.dim()));
  const CrowdEnvConfig& c = s.config;
  const crowd::RobotMotion motion =
      crowd::applyCommand(c.robot, s.pose, s.actions[static_cast<std::size_t>(action)], c.dt);
  s.predicted_humans = s.humans;
  s.predicted_positions.clear();
  for (Agent& h : s.predicted_humans) {
    s.predicted_positions.push_back(h.position);  // where it starts the step
    h.position += h.velocity * c.dt;
  }
  const State::Judgement j = s.judge(xy(s.pose), xy(motion.pose), s.predicted_positions,
                                     s.predicted_humans.data(), s.steps + 1);
  for (std::size_t i = 0; i < s.predicted_humans.size(); ++i)
    s.predicted_positions[i] = s.predicted_humans[i].position;
  const PredictedQuery query(s, motion.pose, motion.velocity);
  s.predicted_raw.resize(s.spec.features.dim());
  s.sensor->measure(query, motion.pose, s.episode.goal, s.predicted_raw);
  normalizeInto(s.predicted_raw, s.spec.features, observation);
  crowd::PredictedStep p;
  p.reward = j.reward;
  p.outcome = j.outcome;
  p.terminated = endsEpisode(j.outcome);
  p.truncated = j.outcome == Outcome::Truncated;
  return p;
}

}  // namespace qplan::plugins
