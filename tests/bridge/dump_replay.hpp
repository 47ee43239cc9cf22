#pragma once
// Replays dumped grid_env test episodes (JSON lines, gzip or plain) through
// PolicyPlanner and compares the rollouts pose by pose. Shared by
// test_dump_replay (the committed curriculum dumps) and test_feature_augmenter.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <nlohmann/json.hpp>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"

namespace qplan_test {

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;

inline std::vector<nlohmann::json> readDump(const std::string& path, std::size_t count) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error("cannot open " + path);
  std::vector<nlohmann::json> out;
  std::string line;
  char buffer[4096];
  while (out.size() < count && gzgets(file, buffer, sizeof buffer) != nullptr) {
    line += buffer;
    if (line.empty() || line.back() != '\n') continue;
    out.push_back(nlohmann::json::parse(line));
    line.clear();
  }
  gzclose(file);
  return out;
}

class CellGoal : public ob::GoalState {
 public:
  explicit CellGoal(const ob::SpaceInformationPtr& si) : ob::GoalState(si) {}
  double distanceGoal(const ob::State* st) const override {
    const Pose2D a = stateToPose(SpaceKind::SE2, st), b = stateToPose(SpaceKind::SE2, getState());
    return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
  }
};

struct ReplayStats {
  int episodes = 0, identical = 0, successes = 0;
};

/// Replays the first `episodes` episodes of `dump` with `config`; every
/// episode must retrace grid_env's poses and outcome (a gtest failure each).
inline ReplayStats replayDump(const PolicyPlannerConfig& config, const std::string& dump,
                              std::size_t episodes) {
  ReplayStats stats;
  for (const nlohmann::json& e : readDump(dump, episodes)) {
    // A point robot moves like corner_cutting: allow, a circle of radius
    // 0 < r < 0.5 cells like forbid (docs/ompl-bridge.md, "Collision checking").
    const std::string rule = e.at("corner_cutting");
    EXPECT_TRUE(rule == "allow" || rule == "forbid") << rule;
    const GridMap map = GridMap::fromRows(e.at("map").get<std::vector<std::string>>());
    auto si = makeSpaceInformation(
        map, rule == "allow" ? RobotShape::point() : RobotShape::circle(0.25), SpaceKind::SE2);
    PolicyPlanner planner(si, config);
    planner.setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    const auto s = e.at("start").get<std::vector<int>>();
    const auto g = e.at("goal").get<std::vector<int>>();
    const Eigen::Vector2d sc = map.cellCentre({s[0], s[1]}), gc = map.cellCentre({g[0], g[1]});
    poseToState(SpaceKind::SE2, {sc.x(), sc.y(), s[2] * M_PI / 4.0}, start.get());
    poseToState(SpaceKind::SE2, {gc.x(), gc.y(), 0.0}, goal.get());
    pdef->addStartState(start);
    auto goal_region = std::make_shared<CellGoal>(si);
    goal_region->setState(goal);
    goal_region->setThreshold(0.49);  // the goal cell, any heading
    pdef->setGoal(goal_region);
    planner.setProblemDefinition(pdef);
    const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(30.0));

    std::vector<std::vector<int>> poses;
    for (const GridPose& p : planner.lastRollout()) poses.push_back({p.x, p.y, p.heading});
    auto expected = e.at("poses").get<std::vector<std::vector<int>>>();
    const std::string outcome = e.at("outcome");
    // grid_env records the pose a collision would have reached; the planner
    // rejects that motion and stops before it.
    if (outcome == "collision") {
      expected.pop_back();
      EXPECT_EQ(planner.lastRolloutEnd(), RolloutEnd::InvalidMotion);
    }
    const bool success = status == ob::PlannerStatus::EXACT_SOLUTION;
    ++stats.episodes;
    stats.successes += success ? 1 : 0;
    const bool same = poses == expected && success == (outcome == "success");
    stats.identical += same ? 1 : 0;
    EXPECT_TRUE(same) << dump << " episode seed " << e.at("seed") << ": grid_env " << outcome
                      << " in " << expected.size() << " poses, PolicyPlanner "
                      << toString(planner.lastRolloutEnd()) << " in " << poses.size();
  }
  return stats;
}

}  // namespace qplan_test
