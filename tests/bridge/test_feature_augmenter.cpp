// A feature augmenter added in one place — the heading_one_hot plugin, listed
// in one config — is seen by training (grid_env, loaded as a plugin, inside
// qplan::runtime::train, loads it by name) and by planning (PolicyPlanner built
// from the training run's config.yaml loads it too): the policy is trained on
// it, and the planner's rollouts retrace the run's greedy test episodes
// exactly, which they could not if the planner observed anything else.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include <ompl/util/Console.h>

#include "dump_replay.hpp"
#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/runtime/training.hpp"

using namespace qplan;
using namespace qplan::bridge;
using namespace qplan_test;
namespace fs = std::filesystem;

namespace {

/// configs/paper/empty.yaml with the augmenter and a small budget.
Params augmentedConfig() {
  Params config = loadConfigFile(std::string(QPLAN_SOURCE_DIR) + "/configs/paper/empty.yaml");
  for (const char* o : {"environment.augmenters=[heading_one_hot]", "training.episodes=200",
                        "training.learn_calls_per_round=100", "training.eval_episodes=20",
                        "training.test_episodes=60"})
    config.applyOverride(o);
  return config;
}

}  // namespace

TEST(FeatureAugmenter, TrainingAndPlanningBothSeeAnAugmenterAddedInOnePlace) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const fs::path out =
      fs::temp_directory_path() / ("qplan_feature_augmenter_" + std::to_string(::getpid()));
  fs::remove_all(out);
  runtime::TrainingOptions options;
  options.test_dump_path = (out / "test_episodes.jsonl").string();
  const runtime::TrainingResult result =
      runtime::train(augmentedConfig(), out.string(), {}, options);
  ASSERT_EQ(result.test.episodes, 60);

  // Training saw it: the config as used lists it, and the policy was built
  // for 5 sensor features + 8 augmenter features.
  const PolicyPlannerConfig planning =
      policyPlannerConfigFromFile((out / "config.yaml").string(), result.weights_path);
  Params environment = planning.environment.clone();
  std::vector<Params> listed = environment.getMapList("augmenters", "plugin");
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].getString("plugin"), "heading_one_hot");
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, planning);  // loads the 13-input weights: dimensions must agree
  // The planner loaded the same plugin, from its file.
  const grid::FeatureAugmenters& augmenters = planner.observationModel().augmenters();
  ASSERT_EQ(augmenters.size(), 1u);
  EXPECT_EQ(augmenters[0].name, "heading_one_hot");
  const auto info = PluginLoader::libraryInfo(augmenters[0].library.get());
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->kind, "feature_augmenter");
  // ... and a LoadedPolicy lists it among its plugin files, between the sensor
  // and the policy: what bench summaries record.
  const auto loaded = LoadedPolicy::load(planning);
  std::vector<std::string> roles;
  for (const auto& p : loaded->plugins()) roles.push_back(p.role + " " + p.info.name);
  EXPECT_EQ(roles, (std::vector<std::string>{"environment.sensor sector3",
                                             "environment.augmenters[0] heading_one_hot",
                                             "policy double_bp_q"}));
  const BoxSpace& space = planner.observationModel().observationSpace();
  ASSERT_EQ(space.dim(), 13);
  EXPECT_EQ(space.names[5], "heading_is_0");
  EXPECT_EQ(space.names[12], "heading_is_7");

  // Planning sees the same values: every greedy test episode is retraced.
  const ReplayStats stats = replayDump(planning, options.test_dump_path, 60);
  EXPECT_EQ(stats.episodes, 60);
  EXPECT_EQ(stats.identical, stats.episodes);
  EXPECT_GT(stats.successes, 0);
  fs::remove_all(out);
}

TEST(FeatureAugmenter, WithoutTheAugmenterThePlannerCannotLoadTheWeights) {
  // The planner builds its observation from the config: drop the augmenter
  // and the 13-input weights no longer fit a 5-input policy.
  const fs::path out =
      fs::temp_directory_path() / ("qplan_feature_augmenter_b_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const runtime::TrainingResult result = runtime::train(augmentedConfig(), out.string(), {});
  PolicyPlannerConfig planning =
      policyPlannerConfigFromFile((out / "config.yaml").string(), result.weights_path);
  planning.environment.set("augmenters", std::vector<std::string>{});
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  try {
    PolicyPlanner planner(si, planning);
    FAIL() << "13-input weights loaded into a 5-input policy";
  } catch (const Error& e) {
    // The weights file names the architecture it was saved for.
    const std::string what = e.what();
    EXPECT_NE(what.find(result.weights_path), std::string::npos) << what;
  }
  fs::remove_all(out);
}

TEST(FeatureAugmenter, AnUnknownAugmenterIsAPluginNotFoundErrorListingThePluginsThere) {
  Params config = augmentedConfig();
  config.applyOverride("environment.augmenters=[no_such_augmenter]");
  try {
    runtime::validateTrainingConfig(config);
    FAIL() << "accepted";
  } catch (const PluginNotFoundError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("augmenters"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_augmenter"), std::string::npos) << what;
    EXPECT_NE(what.find("heading_one_hot (feature_augmenter)"), std::string::npos) << what;
  }
}

TEST(FeatureAugmenter, APlannerGivenAPluginOfAnotherKindRefusesItAsTrainingDoes) {
  // The planner loads augmenters through the same code as grid_env: a sensor
  // named as an augmenter is a PluginKindError located at the entry (before
  // any weights are read).
  PolicyPlannerConfig planning = policyPlannerConfigFromFile(
      std::string(QPLAN_SOURCE_DIR) + "/configs/paper/empty.yaml", "never_read.qpw");
  planning.environment.set("augmenters", std::vector<std::string>{"sector3"});
  auto si = makeSpaceInformation(GridMap(9, 9), RobotShape::point(), SpaceKind::SE2);
  try {
    PolicyPlanner planner(si, planning);
    FAIL() << "a sensor was accepted as a feature augmenter";
  } catch (const PluginKindError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("environment.augmenters[0].plugin"), std::string::npos) << what;
    EXPECT_NE(what.find("is a sensor, but a feature_augmenter was asked for"), std::string::npos)
        << what;
  }
  Params config = augmentedConfig();
  config.applyOverride("environment.augmenters=[sector3]");
  EXPECT_THROW(runtime::validateTrainingConfig(config), PluginKindError);
}
