// PolicyPlanner reproduces the curriculum's own test episodes: on the maps of
// every committed test dump of docs/results/curriculum (both config sets, both
// algorithms, all four stages), the OMPL rollout (FCL world, motion validator,
// and grid::ObservationModel built from the stage's config: sensor, memory
// patch, normalisation, Table 1 / sensor_rule / dead-end masks) takes exactly
// the grid poses grid_env took, and ends the same way. This is what makes
// obstacle-trained weights usable outside grid_env.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/observation_model.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kRun = std::string(QPLAN_SOURCE_DIR) + "/docs/results/curriculum/";

std::vector<nlohmann::json> readDump(const std::string& path, std::size_t count) {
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

/// The stage's config as the bridge reads it. The committed config.yaml files
/// name the rules table by the absolute path of the machine that ran them;
/// this checkout's copy of the same table is used instead.
PolicyPlannerConfig stageConfig(const std::string& stage_dir) {
  PolicyPlannerConfig config =
      policyPlannerConfigFromFile(stage_dir + "/config.yaml", stage_dir + "/weights.qpw");
  if (config.environment.has("rules_file"))
    config.environment.set("rules_file",
                           std::string(QPLAN_SOURCE_DIR) + "/configs/rules/table1.csv");
  return config;
}

ReplayStats replay(const std::string& stage_dir, std::size_t episodes) {
  const PolicyPlannerConfig config = stageConfig(stage_dir);
  ReplayStats stats;
  for (const nlohmann::json& e : readDump(stage_dir + "/test_episodes.jsonl.gz", episodes)) {
    EXPECT_EQ(e.at("corner_cutting"), "allow");  // a point robot's motion rule
    const GridMap map = GridMap::fromRows(e.at("map").get<std::vector<std::string>>());
    auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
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
    EXPECT_TRUE(same) << stage_dir << " episode seed " << e.at("seed") << ": grid_env " << outcome
                      << " in " << expected.size() << " poses, PolicyPlanner "
                      << toString(planner.lastRolloutEnd()) << " in " << poses.size();
  }
  return stats;
}

}  // namespace

struct DumpCase {
  std::string run;  // <config set>/<algorithm>/<stage>
  int successes;    // successes among the dump's first 200 episodes, as grid_env recorded them
};
void PrintTo(const DumpCase& c, std::ostream* os) {
  *os << c.run;
}

class DumpReplay : public ::testing::TestWithParam<DumpCase> {};

TEST_P(DumpReplay, PolicyPlannerRetracesEveryEpisode) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const ReplayStats stats = replay(kRun + GetParam().run, 200);
  EXPECT_EQ(stats.episodes, 200);
  EXPECT_EQ(stats.identical, stats.episodes);
  EXPECT_EQ(stats.successes, GetParam().successes);
}

// Every committed dump, the first 200 of its 1000 test episodes.
INSTANTIATE_TEST_SUITE_P(EveryCommittedDump, DumpReplay,
                         ::testing::Values(DumpCase{"qplan/double_bp_q/empty", 200},
                                           DumpCase{"qplan/double_bp_q/sparse", 200},
                                           DumpCase{"qplan/double_bp_q/dense", 200},
                                           DumpCase{"qplan/double_bp_q/special", 200},
                                           DumpCase{"qplan/double_q_tabular/empty", 197},
                                           DumpCase{"qplan/double_q_tabular/sparse", 190},
                                           DumpCase{"qplan/double_q_tabular/dense", 190},
                                           DumpCase{"qplan/double_q_tabular/special", 191},
                                           DumpCase{"paper/double_bp_q/empty", 139},
                                           DumpCase{"paper/double_bp_q/sparse", 135},
                                           DumpCase{"paper/double_bp_q/dense", 98},
                                           DumpCase{"paper/double_bp_q/special", 111},
                                           DumpCase{"paper/double_q_tabular/empty", 137},
                                           DumpCase{"paper/double_q_tabular/sparse", 90},
                                           DumpCase{"paper/double_q_tabular/dense", 102},
                                           DumpCase{"paper/double_q_tabular/special", 132}),
                         [](const ::testing::TestParamInfo<DumpCase>& param_info) {
                           std::string name = param_info.param.run;
                           for (char& c : name)
                             if (c == '/') c = '_';
                           return name;
                         });

TEST(DumpReplayConfig, Table1ConfigLoadsTheRulesTableThroughTheSharedModel) {
  // Table 1 used to be refused by the bridge, whose own parser could not load
  // grid_env's rules table; the shared observation model loads it.
  const PolicyPlannerConfig c = stageConfig(kRun + "paper/double_bp_q/special");
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, c);
  EXPECT_TRUE(planner.observationModel().maskModes().table1);
  EXPECT_FALSE(planner.observationModel().maskModes().sensor_rule);
}

TEST(DumpReplayConfig, ReadsMemoryAndDeadEndSettingsThroughTheSharedModel) {
  const PolicyPlannerConfig c = stageConfig(kRun + "qplan/double_bp_q/dense");
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, c);
  const grid::ObservationModel& model = planner.observationModel();
  EXPECT_EQ(model.memoryPatchRadius(), 3);
  EXPECT_EQ(model.deadEndLookahead(), 6);
  EXPECT_TRUE(model.maskModes().sensor_rule);
  EXPECT_FALSE(model.maskModes().motion_valid);
  EXPECT_FALSE(c.motion_validator_mask);
  EXPECT_EQ(model.observationSpace().dim(), model.sensorDim() + grid::visitedPatchSize(3));
}

TEST(DumpReplayConfig, AnUnknownMaskIsAConfigErrorNamingTheKey) {
  PolicyPlannerConfig c = stageConfig(kRun + "qplan/double_bp_q/dense");
  c.environment.set("mask", std::string("bogus"));
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  try {
    PolicyPlanner planner(si, c);
    FAIL() << "mask 'bogus' accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mask"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos) << e.what();
  }
}
