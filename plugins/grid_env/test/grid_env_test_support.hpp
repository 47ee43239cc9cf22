#pragma once
// Shared by grid_env's tests (test_grid_env.cpp, test_grid_env_masks.cpp):
// an environment over the three-sector sensor, the 7x7 corner task and
// helpers reading observations back.
//
// Most hand-worked cases use a 7x7 map with min_start_goal_distance 8: only
// opposite corners are that far apart (hypot(6,6) = 8.49, hypot(6,5) = 7.81),
// so the task is one of four, and we pick a seed whose task is start (0,0),
// goal (6,6). The start heading then points at the goal: NE (h1).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <array>
#include "grid_env.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/action_masks.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "reward.hpp"
#include "sector_sensor.hpp"

namespace qplan::plugins {
namespace {

using grid::deadEndFreeMask;
using grid::MaskModes;
using grid::motionValidMask;
using grid::RulesTable;
using grid::sensorRuleMask;

const double kSqrt2 = std::sqrt(2.0);
const std::string kTable1 = QPLAN_SOURCE_DIR "/configs/rules/table1.csv";

inline std::unique_ptr<GridEnv> makeEnv(Params env_params,
                                        Params sensor_params = Params("sensor")) {
  auto sensor = std::make_unique<SectorSensor>();
  sensor->configure(sensor_params);
  auto env = std::make_unique<GridEnv>();
  env->configure(env_params, adoptInProcess<Sensor>(std::move(sensor)));
  return env;
}

inline Params cornerParams() {
  Params p("env");
  p.set("width", 7).set("height", 7).set("min_start_goal_distance", 8.0);
  return p;
}

// First seed whose task satisfies `pred`.
inline std::uint64_t findSeed(GridEnv& env, const std::function<bool(const GridEpisode&)>& pred) {
  for (std::uint64_t seed = 0; seed < 10000; ++seed) {
    env.reset(seed, ResetOptions{});
    if (pred(env.gridEpisode())) return seed;
  }
  ADD_FAILURE() << "no seed found";
  return 0;
}

inline std::uint64_t cornerSeed(GridEnv& env) {
  return findSeed(env, [](const GridEpisode& e) {
    return e.start.cell() == GridCell{0, 0} && e.goal == GridCell{6, 6};
  });
}

// Sensor readings (d_left, d_front, d_right) back from a normalised observation.
inline std::array<int, 3> readings(const Eigen::VectorXd& obs) {
  return {static_cast<int>(std::lround(obs(0) * 3)), static_cast<int>(std::lround(obs(1) * 3)),
          static_cast<int>(std::lround(obs(2) * 3))};
}

// The reward's d: smallest reading, "none" (0) counted as range + 1 = 4.
inline double obstacleTerm(const std::array<int, 3>& r) {
  double d = 4.0;
  for (int v : r)
    if (v > 0) d = std::min(d, static_cast<double>(v));
  return d;
}

inline double goalDistance(const GridPose& p, GridCell goal) {
  return std::hypot(goal.x - p.x, goal.y - p.y);
}

}  // namespace
}  // namespace qplan::plugins
