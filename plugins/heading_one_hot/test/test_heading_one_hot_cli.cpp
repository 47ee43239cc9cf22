// `qplan train` and `qplan eval` with heading_one_hot named in
// environment.augmenters (heading_one_hot.yaml): the real binary and plugins.
// The run records the augmenter's plugin file like the sensor's, the policy
// is built for the 13 features, evaluation of the run's config.yaml works,
// and a bad augmenters entry is refused naming file:line and key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;
using nlohmann::json;

const std::string kConfig = QPLAN_HEADING_ONE_HOT_CONFIG;

class HeadingOneHotCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("QPLAN_PLUGIN_PATH");  // only the build tree's plugins
    dir_ = new TempDir("qplan_heading_one_hot_cli");
    train_ = new RunResult(runQplan({"train", kConfig, "--out", run(), "--quiet"}));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete dir_;
  }
  static std::string run() { return dir_->file("run"); }

  /// A config over heading_one_hot.yaml whose environment section ends with
  /// `augmenters_lines`; returns its path.
  static std::string configWith(const std::string& name, const std::string& augmenters_lines) {
    const std::string path = dir_->file(name);
    writeFile(path, "base: " + kConfig + "\nenvironment:\n" + augmenters_lines);
    return path;
  }
  /// Trains `config` and expects it refused with `exit_code` before anything is written.
  static RunResult expectRefused(const std::string& config, int exit_code) {
    const std::string out = dir_->file("refused");
    const RunResult r = runQplan({"train", config, "--out", out, "--quiet"});
    EXPECT_EQ(r.exit_code, exit_code) << describe(r);
    EXPECT_FALSE(fs::exists(out)) << describe(r);
    return r;
  }

  static TempDir* dir_;
  static RunResult* train_;
};
TempDir* HeadingOneHotCli::dir_ = nullptr;
RunResult* HeadingOneHotCli::train_ = nullptr;

/// The entry of `plugins` (run.json or summary.json) with `role`.
json pluginWithRole(const json& plugins, const std::string& role) {
  for (const auto& p : plugins)
    if (p.at("role") == role) return p;
  ADD_FAILURE() << "no plugin with role " << role << " in " << plugins.dump();
  return json::object();
}

TEST_F(HeadingOneHotCli, TrainRecordsTheAugmenterLikeTheSensor) {
  ASSERT_EQ(train_->exit_code, 0) << describe(*train_);
  for (const char* file : {"run.json", "summary.json"}) {
    SCOPED_TRACE(file);
    const json plugins = json::parse(readFile(run() + "/" + file)).at("plugins");
    const json augmenter = pluginWithRole(plugins, "environment.augmenters[0]");
    const json sensor = pluginWithRole(plugins, "environment.sensor");
    EXPECT_EQ(augmenter.value("name", ""), "heading_one_hot");
    EXPECT_EQ(augmenter.value("kind", ""), "feature_augmenter");
    EXPECT_EQ(augmenter.value("version", ""), "1.0.0");
    EXPECT_EQ(augmenter.value("abi", 0), sensor.value("abi", -1));
    EXPECT_EQ(augmenter.value("interface_hash", ""), sensor.value("interface_hash", "?"));
    EXPECT_CONTAINS(augmenter.value("path", ""), "/qplan_heading_one_hot.so");
    EXPECT_TRUE(fs::exists(augmenter.value("path", ""))) << augmenter.dump();
  }
  // The config as used names it, as a plugin section.
  const std::string used = readFile(run() + "/config.yaml");
  EXPECT_CONTAINS(used, "augmenters: [{plugin: heading_one_hot}]");
}

TEST_F(HeadingOneHotCli, EvalOfTheRunPlansWithTheFeaturesItWasTrainedOn) {
  ASSERT_EQ(train_->exit_code, 0) << describe(*train_);
  const std::string weights = run() + "/weights.qpw";
  const RunResult r = runQplan({"eval", run() + "/config.yaml", "--weights", weights, "--episodes",
                                "30", "--seed", "4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const json report = json::parse(r.out);
  EXPECT_EQ(report.at("episodes"), 30);
  // The same weights under the config without the augmenter: a 5-input
  // policy cannot take 13-input weights, and the error names the file.
  const RunResult without =
      runQplan({"eval", run() + "/config.yaml", "--set", "environment.augmenters=[]", "--weights",
                weights, "--episodes", "30", "--seed", "4", "--json"});
  EXPECT_NE(without.exit_code, 0) << describe(without);
  EXPECT_CONTAINS(without.err, weights);
}

TEST_F(HeadingOneHotCli, TheBareNameIsShorthandForThePluginSection) {
  ASSERT_EQ(train_->exit_code, 0) << describe(*train_);
  const std::string out = dir_->file("shorthand");
  const RunResult r =
      runQplan({"train", kConfig, "--set", "environment.augmenters=[heading_one_hot]", "--out", out,
                "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(readFile(out + "/weights.qpw"), readFile(run() + "/weights.qpw"))
      << "the same augmenter, the same run";
  EXPECT_CONTAINS(readFile(out + "/config.yaml"), "augmenters: [{plugin: heading_one_hot}]");
}

TEST_F(HeadingOneHotCli, AnUnknownKeyOfAnEntryIsAConfigErrorAtItsLine) {
  const std::string config = configWith(
      "bad_key.yaml", "  augmenters:\n    - plugin: heading_one_hot\n      headings: 8\n");
  const RunResult r = expectRefused(config, 2);
  EXPECT_CONTAINS(r.err, config + ":5:");
  EXPECT_CONTAINS(r.err,
                  "environment.augmenters[0].headings: unknown key for plugin "
                  "'heading_one_hot'");
}

TEST_F(HeadingOneHotCli, AnEntryWithoutAPluginIsAConfigErrorAtItsLine) {
  const std::string config = configWith("no_plugin.yaml", "  augmenters:\n    - {name: x}\n");
  const RunResult r = expectRefused(config, 2);
  EXPECT_CONTAINS(r.err, config + ":4:");
  EXPECT_CONTAINS(r.err, "environment.augmenters[0]: missing required key 'plugin'");
}

TEST_F(HeadingOneHotCli, AugmentersThatAreNoListAreAConfigErrorAtTheKey) {
  const std::string config =
      configWith("no_list.yaml", "  augmenters: {plugin: heading_one_hot}\n");
  const RunResult r = expectRefused(config, 2);
  EXPECT_CONTAINS(r.err, config + ":3:");
  EXPECT_CONTAINS(r.err, "environment.augmenters: expected a list of maps or names");
}

TEST_F(HeadingOneHotCli, AnUnknownNameIsAPluginErrorListingWhatThereIs) {
  const std::string config =
      configWith("unknown.yaml", "  augmenters:\n    - heading_one_hot\n    - no_such_augmenter\n");
  const RunResult r = expectRefused(config, 3);
  EXPECT_CONTAINS(r.err, config + ":5:");
  EXPECT_CONTAINS(r.err, "environment.augmenters[1].plugin: no plugin named 'no_such_augmenter'");
  EXPECT_CONTAINS(r.err, "heading_one_hot (feature_augmenter)");
}

TEST_F(HeadingOneHotCli, APluginOfAnotherKindIsAPluginKindError) {
  const std::string config = configWith("sensor.yaml", "  augmenters: [sector3]\n");
  const RunResult r = expectRefused(config, 3);
  EXPECT_CONTAINS(r.err, config + ":3:");
  EXPECT_CONTAINS(r.err, "is a sensor, but a feature_augmenter was asked for here");
}

TEST_F(HeadingOneHotCli, PluginsListsItsKind) {
  const RunResult r = runQplan({"plugins"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  bool found = false;
  for (const auto& line : splitLines(r.out))
    if (line.rfind("heading_one_hot ", 0) == 0) {
      found = true;
      EXPECT_CONTAINS(line, " feature_augmenter ");
    }
  EXPECT_TRUE(found) << r.out;
}

}  // namespace
