// PolicyPlanner reproduces the curriculum's own test episodes: on the maps of
// every committed test dump of docs/results/curriculum (both config sets, both
// algorithms, all four stages; and the rooms set's three stages, which turn in
// place), the OMPL rollout (FCL world, motion validator,
// and grid::ObservationModel built from the stage's config: sensor, memory
// patch, normalisation, Table 1 / sensor_rule / dead-end masks) takes exactly
// the grid poses grid_env took, and ends the same way. This is what makes
// obstacle-trained weights usable outside grid_env.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include "dump_replay.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/observation_model.hpp"

using namespace qplan;
using namespace qplan::bridge;
using namespace qplan_test;

namespace {

const std::string kRun = std::string(QPLAN_SOURCE_DIR) + "/docs/results/curriculum/";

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
  return replayDump(stageConfig(stage_dir), stage_dir + "/test_episodes.jsonl.gz", episodes);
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
INSTANTIATE_TEST_SUITE_P(
    EveryCommittedDump, DumpReplay,
    ::testing::Values(
        DumpCase{"qplan/double_bp_q/empty", 200}, DumpCase{"qplan/double_bp_q/sparse", 200},
        DumpCase{"qplan/double_bp_q/dense", 200}, DumpCase{"qplan/double_bp_q/special", 200},
        DumpCase{"qplan/double_q_tabular/empty", 197},
        DumpCase{"qplan/double_q_tabular/sparse", 190},
        DumpCase{"qplan/double_q_tabular/dense", 190},
        DumpCase{"qplan/double_q_tabular/special", 191}, DumpCase{"paper/double_bp_q/empty", 143},
        DumpCase{"paper/double_bp_q/sparse", 126}, DumpCase{"paper/double_bp_q/dense", 90},
        DumpCase{"paper/double_bp_q/special", 119}, DumpCase{"paper/double_q_tabular/empty", 137},
        DumpCase{"paper/double_q_tabular/sparse", 90},
        DumpCase{"paper/double_q_tabular/dense", 102},
        DumpCase{"paper/double_q_tabular/special", 132},
        // Turning in place, corner_cutting: forbid (a
        // circle robot), issue #11 §5.
        DumpCase{"rooms/double_bp_q/empty", 200}, DumpCase{"rooms/double_bp_q/rooms", 76},
        DumpCase{"rooms/double_bp_q/mixed", 97}),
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
