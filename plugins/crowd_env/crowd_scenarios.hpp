#pragma once
// Where crowd_env puts the robot and the humans at reset, and where humans
// go next: CrowdNav's circle and square crossings and map_crossing (random
// free points of a static map). Pure functions of their inputs and the Rng.
#include <optional>
#include <string>
#include <vector>

#include "crowd_env.hpp"

namespace qplan::plugins {

/// The static walls of a map file: its occupied cells merged into boxes, and a
/// one-cell frame around it (outside the map counts as occupied). Throws
/// FileFormatError (from the loader) naming the file.
std::vector<crowd::Box> mapWalls(const std::string& path, crowd::Vec2* lo, crowd::Vec2* hi);

struct CrowdTask {
  Pose2D start;
  crowd::Vec2 goal{0.0, 0.0};
  std::vector<crowd::Agent> humans;
};

/// Region a random point is drawn in (map_crossing: the map's bounds).
struct CrowdArena {
  crowd::Vec2 lo{0.0, 0.0};
  crowd::Vec2 hi{0.0, 0.0};
};

/// Draws the robot's start and goal and every human with a bounded number of
/// tries each, all clear of the walls; std::nullopt when they do not fit, with
/// `placed` the humans placed, or -1 when the robot's start and goal did not.
std::optional<CrowdTask> drawCrowdTask(const CrowdEnvConfig& config, const crowd::WallIndex& walls,
                                       const CrowdArena& arena, Rng& rng, int* placed);

/// A new goal for human `index` of `agents` (index 0 is the robot): on the
/// scenario's circle, in the opposite half of the square, or a free point in
/// line of sight on a map; keeps away from the other agents' positions and
/// goals. Returns the current goal when no new one is found in the tries.
crowd::Vec2 nextHumanGoal(const CrowdEnvConfig& config, const crowd::WallIndex& walls,
                          const CrowdArena& arena, const std::vector<crowd::Agent>& agents,
                          int index, Rng& rng);

/// Replaces human `index` of `agents` by a new arrival, as CrowdNav++'s
/// holonomic end_goal_changing does (crowd_sim_var_num.py): a fresh start and
/// goal for the scenario, placed as at reset, apart from every agent's
/// position and goal (the replaced one's included, as in CrowdNav++). Its
/// model, radius and speeds are kept (the dump records one radius per human;
/// CrowdNav++ draws new ones), and a centred start noise scales with
/// speedLimit() where reset uses the speed drawn before speed_cap. Returns
/// false, changing nothing, when no place is found in the tries.
bool respawnHuman(const CrowdEnvConfig& config, const crowd::WallIndex& walls,
                  const CrowdArena& arena, std::vector<crowd::Agent>& agents, int index, Rng& rng);

}  // namespace qplan::plugins
