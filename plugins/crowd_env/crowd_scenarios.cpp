#include "crowd_scenarios.hpp"

#include <algorithm>
#include <cmath>

#include "qplan/maps/map_files.hpp"

namespace qplan::plugins {

namespace {

using crowd::Agent;
using crowd::Vec2;

constexpr int kPlacementTries = 1000;
constexpr int kGoalTries = 100;  // goals in line of sight per free start, on a map

double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform01();
}

/// Free of walls by `clearance` (and, on a map, inside its bounds).
bool clearOfWalls(const crowd::WallIndex& walls, const Vec2& p, double clearance) {
  return walls.empty() || walls.segmentDistance(p, p, clearance) >= clearance;
}

bool lineOfSight(const crowd::WallIndex& walls, const Vec2& a, const Vec2& b, double clearance) {
  return walls.empty() || walls.segmentDistance(a, b, clearance) >= clearance;
}

/// CrowdNav's test: at least radius + other radius + discomfort distance from
/// every agent's position and goal.
bool apartFrom(const std::vector<Agent>& agents, const Vec2& p, double radius, double discomfort,
               int skip = -1) {
  for (int j = 0; j < static_cast<int>(agents.size()); ++j) {
    if (j == skip) continue;
    const Agent& a = agents[static_cast<std::size_t>(j)];
    const double min_distance = radius + a.radius + discomfort;
    if ((p - a.position).norm() < min_distance || (p - a.goal).norm() < min_distance) return false;
  }
  return true;
}

Vec2 randomPoint(const CrowdArena& arena, Rng& rng) {
  const double x = uniform(rng, arena.lo.x(), arena.hi.x());
  return {x, uniform(rng, arena.lo.y(), arena.hi.y())};
}

/// A random angle on the circle plus a start noise in each coordinate:
/// CrowdNav's uniform +-v_pref/2 (`centred`, also every goal change's), or
/// CrowdNav++'s uniform [0, 2) m (`positive`, crowd_sim_var_num.py's
/// generate_circle_crossing_human).
Vec2 circlePoint(double radius, double speed, StartNoise noise, Rng& rng) {
  const double angle = rng.uniform01() * 2.0 * M_PI;
  double noise_x = 0.0, noise_y = 0.0;
  if (noise == StartNoise::Centred) {
    noise_x = (rng.uniform01() - 0.5) * speed;
    noise_y = (rng.uniform01() - 0.5) * speed;
  } else {
    noise_x = rng.uniform01() * 2.0;
    noise_y = rng.uniform01() * 2.0;
  }
  return {radius * std::cos(angle) + noise_x, radius * std::sin(angle) + noise_y};
}

/// A start and goal for `human` (its model, radius and speed already set),
/// clear of the walls and apart from every agent of `others`; false when
/// none is found in the tries.
bool placeHuman(const CrowdEnvConfig& c, const crowd::WallIndex& walls, const CrowdArena& arena,
                const std::vector<Agent>& others, double noise_speed, Agent& human, Rng& rng) {
  for (int t = 0; t < kPlacementTries; ++t) {
    Vec2 p(0.0, 0.0), g(0.0, 0.0);
    switch (c.scenario) {
      case CrowdScenario::CircleCrossing:
        p = circlePoint(c.circle_radius, noise_speed, c.humans.start_noise, rng);
        g = -p;
        break;
      case CrowdScenario::SquareCrossing: {
        const double sign = rng.uniform01() > 0.5 ? -1.0 : 1.0;
        p = {rng.uniform01() * c.square_width * 0.5 * sign,
             (rng.uniform01() - 0.5) * c.square_width};
        g = {rng.uniform01() * c.square_width * 0.5 * -sign,
             (rng.uniform01() - 0.5) * c.square_width};
        break;
      }
      case CrowdScenario::MapCrossing: {
        p = randomPoint(arena, rng);
        if (!clearOfWalls(walls, p, human.radius)) continue;
        bool reachable = false;  // a goal in line of sight, of kGoalTries draws
        for (int u = 0; u < kGoalTries && !reachable; ++u) {
          g = randomPoint(arena, rng);
          reachable =
              clearOfWalls(walls, g, human.radius) && lineOfSight(walls, p, g, human.radius);
        }
        if (!reachable) continue;
        break;
      }
    }
    if (!clearOfWalls(walls, p, human.radius) || !clearOfWalls(walls, g, human.radius)) continue;
    if (!apartFrom(others, p, human.radius, c.discomfort_distance)) continue;
    human.position = p;
    human.goal = g;
    human.velocity = Vec2(0.0, 0.0);
    return true;
  }
  return false;
}

}  // namespace

std::vector<crowd::Box> mapWalls(const std::string& path, Vec2* lo, Vec2* hi) {
  const GridMap map = maps::loadMapFile(path);
  const double r = map.resolution();
  const Vec2 o = map.origin();
  std::vector<crowd::Box> boxes;
  // Row runs of occupied cells, each merged upward with identical runs above.
  struct Run {
    int x0, x1, y0;
  };
  std::vector<Run> open;
  auto close = [&](const Run& run, int y_end) {
    boxes.push_back({o + r * Vec2(run.x0, run.y0), o + r * Vec2(run.x1, y_end)});
  };
  for (int y = 0; y <= map.height(); ++y) {
    std::vector<Run> row;
    if (y < map.height())
      for (int x = 0; x < map.width();) {
        if (!map.occupied(x, y)) {
          ++x;
          continue;
        }
        int x1 = x;
        while (x1 < map.width() && map.occupied(x1, y)) ++x1;
        row.push_back({x, x1, y});
        x = x1;
      }
    std::vector<Run> next;
    for (Run run : row) {
      for (const Run& o_run : open)
        if (o_run.x0 == run.x0 && o_run.x1 == run.x1) run.y0 = o_run.y0;
      next.push_back(run);
    }
    for (const Run& o_run : open) {
      bool continued = false;
      for (const Run& n : next) continued |= (n.x0 == o_run.x0 && n.x1 == o_run.x1);
      if (!continued) close(o_run, y);
    }
    open = std::move(next);
  }
  // The frame: one cell outside the map on every side.
  const double w = map.width() * r, h = map.height() * r;
  boxes.push_back({o + Vec2(-r, -r), o + Vec2(w + r, 0.0)});
  boxes.push_back({o + Vec2(-r, h), o + Vec2(w + r, h + r)});
  boxes.push_back({o + Vec2(-r, 0.0), o + Vec2(0.0, h)});
  boxes.push_back({o + Vec2(w, 0.0), o + Vec2(w + r, h)});
  *lo = o;
  *hi = o + Vec2(w, h);
  return boxes;
}

std::optional<CrowdTask> drawCrowdTask(const CrowdEnvConfig& c, const crowd::WallIndex& walls,
                                       const CrowdArena& arena, Rng& rng, int* placed) {
  CrowdTask task;
  *placed = 0;
  const double rr = c.robot.radius;
  // The robot.
  Vec2 start(0.0, 0.0), goal(0.0, 0.0);
  if (c.robot_placement == RobotPlacement::Antipodal) {
    start = {0.0, -c.circle_radius};
    goal = {0.0, c.circle_radius};
    if (!clearOfWalls(walls, start, rr) || !clearOfWalls(walls, goal, rr)) {
      *placed = -1;
      return std::nullopt;
    }
  } else if (c.scenario != CrowdScenario::MapCrossing) {
    // CrowdNav++'s draw: start and goal together, rejected together, in the
    // square of robot.placement_half_width when it is set.
    const double w = c.robot_placement_half_width;
    const CrowdArena square = w > 0.0 ? CrowdArena{Vec2(-w, -w), Vec2(w, w)} : arena;
    bool found = false;
    for (int t = 0; t < kPlacementTries && !found; ++t) {
      start = randomPoint(square, rng);
      goal = randomPoint(square, rng);
      found = (goal - start).norm() >= c.min_start_goal_distance &&
              clearOfWalls(walls, start, rr) && clearOfWalls(walls, goal, rr);
    }
    if (!found) {
      *placed = -1;
      return std::nullopt;
    }
  } else {
    // On a map most random pairs miss the free space or the line of sight: a
    // free start first, then up to kGoalTries goals for it.
    bool found = false;
    for (int t = 0; t < kPlacementTries && !found; ++t) {
      start = randomPoint(arena, rng);
      if (!clearOfWalls(walls, start, rr)) continue;
      for (int u = 0; u < kGoalTries && !found; ++u) {
        goal = randomPoint(arena, rng);
        found = (goal - start).norm() >= c.min_start_goal_distance &&
                clearOfWalls(walls, goal, rr) && lineOfSight(walls, start, goal, rr);
      }
    }
    if (!found) {
      *placed = -1;
      return std::nullopt;
    }
  }
  const Vec2 heading = goal - start;
  task.start = {start.x(), start.y(), std::atan2(heading.y(), heading.x())};
  task.goal = goal;
  // The humans, each checked against the robot and the humans before it.
  std::vector<Agent> placed_agents;
  Agent robot;
  robot.position = start;
  robot.goal = goal;
  robot.radius = rr;
  placed_agents.push_back(robot);
  const HumanSpec& h = c.humans;
  for (int i = 0; i < h.count; ++i) {
    Agent human;
    human.model = h.models[static_cast<std::size_t>(i) % h.models.size()];
    human.radius = uniform(rng, h.radius_min, h.radius_max);
    human.preferred_speed = uniform(rng, h.speed_min, h.speed_max);
    const double noise_speed = human.preferred_speed;  // CrowdNav's placement noise
    if (h.speed_cap > 0.0) human.preferred_speed = std::min(human.preferred_speed, h.speed_cap);
    if (h.max_speed_drawn) human.max_speed = noise_speed;
    if (!placeHuman(c, walls, arena, placed_agents, noise_speed, human, rng)) return std::nullopt;
    placed_agents.push_back(human);
    task.humans.push_back(human);
    ++*placed;
  }
  return task;
}

Vec2 nextHumanGoal(const CrowdEnvConfig& c, const crowd::WallIndex& walls, const CrowdArena& arena,
                   const std::vector<Agent>& agents, int index, Rng& rng) {
  const Agent& self = agents[static_cast<std::size_t>(index)];
  for (int t = 0; t < kPlacementTries; ++t) {
    Vec2 g(0.0, 0.0);
    switch (c.scenario) {
      case CrowdScenario::CircleCrossing:
        g = circlePoint(c.circle_radius, crowd::speedLimit(self), StartNoise::Centred, rng);
        break;
      case CrowdScenario::SquareCrossing: {
        const double sign = self.position.x() > 0.0 ? -1.0 : 1.0;
        g = {rng.uniform01() * c.square_width * 0.5 * sign,
             (rng.uniform01() - 0.5) * c.square_width};
        break;
      }
      case CrowdScenario::MapCrossing:
        g = randomPoint(arena, rng);
        if (!clearOfWalls(walls, g, self.radius) ||
            !lineOfSight(walls, self.position, g, self.radius))
          continue;
        break;
    }
    if (clearOfWalls(walls, g, self.radius) &&
        apartFrom(agents, g, self.radius, c.discomfort_distance, index))
      return g;
  }
  return self.goal;
}

bool respawnHuman(const CrowdEnvConfig& c, const crowd::WallIndex& walls, const CrowdArena& arena,
                  std::vector<crowd::Agent>& agents, int index, Rng& rng) {
  Agent human = agents[static_cast<std::size_t>(index)];
  // Apart from every agent, the one it replaces included (CrowdNav++ draws
  // with the old human still in place).
  if (!placeHuman(c, walls, arena, agents, crowd::speedLimit(human), human, rng)) return false;
  agents[static_cast<std::size_t>(index)] = human;
  return true;
}

}  // namespace qplan::plugins
