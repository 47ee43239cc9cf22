// crowd_env's parameters: every key, its default and its bounds (README.md).
#include <cmath>

#include "crowd_env_config.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"

namespace qplan::plugins {

namespace {

constexpr double kBig = 1e6;

void readRange(Params& p, const std::string& lo_key, const std::string& hi_key, double lo_min,
               double fallback_lo, double fallback_hi, double& lo, double& hi) {
  lo = p.getDoubleIn(lo_key, lo_min, kBig, fallback_lo);
  hi = p.getDoubleIn(hi_key, lo_min, kBig, std::max(fallback_hi, lo));
  if (hi < lo) p.fail(hi_key, "expected at least " + lo_key + " (" + std::to_string(lo) + ")");
}

}  // namespace

CrowdEnvConfig readCrowdEnvConfig(Params& params) {
  CrowdEnvConfig c;
  const std::string scenario = params.getChoice(
      "scenario", {"circle_crossing", "square_crossing", "map_crossing"}, "circle_crossing");
  c.scenario = scenario == "circle_crossing"   ? CrowdScenario::CircleCrossing
               : scenario == "square_crossing" ? CrowdScenario::SquareCrossing
                                               : CrowdScenario::MapCrossing;
  c.circle_radius = params.getDoubleIn("circle_radius", 0.1, kBig, c.circle_radius);
  c.square_width = params.getDoubleIn("square_width", 0.1, kBig, c.square_width);
  c.dt = params.getDoubleIn("dt", 1e-4, 10.0, c.dt);
  c.time_limit = params.getDoubleIn("time_limit", 1e-3, kBig, c.time_limit);
  if (c.time_limit < c.dt) params.fail("time_limit", "expected at least dt");
  c.discomfort_distance =
      params.getDoubleIn("discomfort_distance", 0.0, kBig, c.discomfort_distance);

  Params robot = params.child("robot", true);
  c.robot.radius = robot.getDoubleIn("radius", 1e-3, kBig, c.robot.radius);
  c.robot.preferred_speed =
      robot.getDoubleIn("preferred_speed", 1e-3, kBig, c.robot.preferred_speed);
  c.robot.kinematics =
      robot.getChoice("kinematics", {"holonomic", "unicycle"}, "holonomic") == "holonomic"
          ? crowd::Kinematics::Holonomic
          : crowd::Kinematics::Unicycle;
  c.robot.max_rotation = robot.getDoubleIn("max_rotation_deg", 1.0, 180.0, 45.0) * M_PI / 180.0;
  c.robot_visible = robot.getBool("visible", c.robot_visible);
  c.goal_tolerance = robot.getDoubleIn("goal_tolerance", 1e-3, kBig, c.robot.radius);
  const std::string placement =
      robot.getChoice("placement", {"antipodal", "uniform"},
                      c.scenario == CrowdScenario::CircleCrossing ? "antipodal" : "uniform");
  c.robot_placement =
      placement == "antipodal" ? RobotPlacement::Antipodal : RobotPlacement::Uniform;
  if (c.robot_placement == RobotPlacement::Antipodal && c.scenario == CrowdScenario::MapCrossing)
    robot.fail("placement", "antipodal needs circle_crossing or square_crossing, not map_crossing");
  c.min_start_goal_distance =
      robot.getDoubleIn("min_start_goal_distance", 0.0, kBig, c.min_start_goal_distance);
  c.robot_placement_half_width =
      robot.getDoubleIn("placement_half_width", 0.0, kBig, c.robot_placement_half_width);
  if (c.robot_placement_half_width > 0.0 &&
      (c.robot_placement != RobotPlacement::Uniform || c.scenario == CrowdScenario::MapCrossing))
    robot.fail("placement_half_width",
               "applies to placement: uniform in circle_crossing or square_crossing only (a "
               "map_crossing task is drawn in the map)");

  Params actions = params.child("actions", true);
  c.speed_samples = static_cast<int>(actions.getIntIn("speeds", 1, 255, c.speed_samples));
  c.heading_samples = static_cast<int>(actions.getIntIn("headings", 1, 255, c.heading_samples));
  if (1 + c.speed_samples * c.heading_samples > ActionMask::kMaxActions)
    actions.fail(
        "headings",
        "1 + speeds x headings = " + std::to_string(1 + c.speed_samples * c.heading_samples) +
            " actions, more than the " + std::to_string(ActionMask::kMaxActions) +
            " an ActionMask holds (qplan/action_mask.hpp)");

  Params humans = params.child("humans", true);
  HumanSpec& h = c.humans;
  h.count = static_cast<int>(humans.getIntIn("count", 0, 10000, h.count));
  h.models.clear();
  for (const std::string& name : humans.getStringList("model", {"orca"})) {
    crowd::MotionModel m;
    if (!crowd::parseMotionModel(name, m))
      humans.fail("model",
                  "unknown motion model '" + name +
                      "' (expected one of: linear, orca, social_force, or a list of them)");
    h.models.push_back(m);
  }
  if (h.models.empty()) humans.fail("model", "expected at least one motion model");
  readRange(humans, "radius_min", "radius_max", 1e-3, 0.3, 0.3, h.radius_min, h.radius_max);
  readRange(humans, "speed_min", "speed_max", 0.0, 1.0, 1.0, h.speed_min, h.speed_max);
  h.respawn_on_arrival = humans.getBool("respawn_on_arrival", h.respawn_on_arrival);
  h.goal_change_on_arrival =
      humans.getBool("goal_change_on_arrival",
                     (c.scenario == CrowdScenario::MapCrossing && !h.respawn_on_arrival) ||
                         h.goal_change_on_arrival);
  if (h.respawn_on_arrival && h.goal_change_on_arrival)
    humans.fail("respawn_on_arrival",
                "expected at most one of respawn_on_arrival (a new human replaces one that "
                "arrives) and goal_change_on_arrival (the same human walks on to a new goal)");
  h.start_noise = humans.getChoice("start_noise", {"centred", "positive"}, "centred") == "centred"
                      ? StartNoise::Centred
                      : StartNoise::Positive;
  if (h.start_noise == StartNoise::Positive && c.scenario != CrowdScenario::CircleCrossing)
    humans.fail("start_noise", "positive is a circle_crossing start noise");
  h.goal_change_period = humans.getDoubleIn("goal_change_period", 0.0, kBig, h.goal_change_period);
  h.goal_change_chance = humans.getDoubleIn("goal_change_chance", 0.0, 1.0, h.goal_change_chance);
  h.speed_cap = humans.getDoubleIn("speed_cap", 0.0, kBig, h.speed_cap);
  h.max_speed_drawn = humans.getChoice("max_speed", {"preferred", "drawn"}, "preferred") == "drawn";

  Params reward = params.child("reward", true);
  c.reward_success = reward.getDoubleIn("success", -kBig, kBig, c.reward_success);
  c.reward_collision = reward.getDoubleIn("collision", -kBig, kBig, c.reward_collision);
  c.discomfort_penalty_factor =
      reward.getDoubleIn("discomfort_penalty_factor", 0.0, kBig, c.discomfort_penalty_factor);
  c.reward_progress = reward.getDoubleIn("progress", -kBig, kBig, c.reward_progress);
  c.reward_timeout = reward.getDoubleIn("timeout", -kBig, kBig, c.reward_timeout);

  Params orca = params.child("orca", true);
  c.orca.neighbor_distance =
      orca.getDoubleIn("neighbor_distance", 0.0, kBig, c.orca.neighbor_distance);
  c.orca.max_neighbors =
      static_cast<int>(orca.getIntIn("max_neighbors", 0, 10000, c.orca.max_neighbors));
  c.orca.time_horizon = orca.getDoubleIn("time_horizon", 1e-3, kBig, c.orca.time_horizon);
  c.orca.time_horizon_obstacles =
      orca.getDoubleIn("time_horizon_obstacles", 1e-3, kBig, c.orca.time_horizon_obstacles);
  c.orca.radius_margin = orca.getDoubleIn("radius_margin", 0.0, kBig, c.orca.radius_margin);
  c.orca.responsibility = orca.getDoubleIn("responsibility", 0.0, 1.0, c.orca.responsibility);
  Params sf = params.child("social_force", true);
  c.social_force.A = sf.getDoubleIn("A", 0.0, kBig, c.social_force.A);
  c.social_force.B = sf.getDoubleIn("B", 1e-3, kBig, c.social_force.B);
  c.social_force.KI = sf.getDoubleIn("KI", 0.0, kBig, c.social_force.KI);
  c.social_force.neighbor_distance =
      sf.getDoubleIn("neighbor_distance", 0.0, kBig, c.social_force.neighbor_distance);

  for (Params box : params.getMapList("walls")) {
    crowd::Box b;
    b.min = {box.getDoubleIn("x_min", -kBig, kBig, 0.0),
             box.getDoubleIn("y_min", -kBig, kBig, 0.0)};
    b.max = {box.getDoubleIn("x_max", -kBig, kBig, 0.0),
             box.getDoubleIn("y_max", -kBig, kBig, 0.0)};
    if (!(b.max.x() > b.min.x())) box.fail("x_max", "expected more than x_min");
    if (!(b.max.y() > b.min.y())) box.fail("y_max", "expected more than y_min");
    c.walls.push_back(b);
  }
  if (params.has("map")) c.map_path = resolveConfigPath(params, params.getString("map"));
  if (c.scenario == CrowdScenario::MapCrossing && c.map_path.empty())
    params.fail("scenario", "map_crossing needs a `map` (any map file qplan loads)");
  return c;
}

}  // namespace qplan::plugins
