// The `qplan` command and its plugins: `qplan plugins`, `qplan check-plugin`,
// and how train handles broken, shadowing, drifted or NaN-reading plugins.
#include <sys/stat.h>

#include <map>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;
namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::TempDir;
using qplan_test::writeFile;

// ---- qplan plugins ----------------------------------------------------------

TEST_F(Cli, PluginsListsTheRealPluginsWithKinds) {
  const RunResult r = runQplan({"plugins"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  for (const auto& [name, kind] :
       std::vector<std::pair<std::string, std::string>>{{"sector3", "sensor"},
                                                        {"ego_patch", "sensor"},
                                                        {"heading_one_hot", "feature_augmenter"},
                                                        {"grid_env", "environment"},
                                                        {"double_bp_q", "policy"},
                                                        {"replay_uniform", "replay_buffer"}}) {
    bool found = false;
    for (const auto& line : splitLines(r.out))
      if (line.rfind(name + " ", 0) == 0) {
        found = true;
        EXPECT_CONTAINS(line, kind);
        EXPECT_CONTAINS(line, std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_" + name + ".so");
      }
    EXPECT_TRUE(found) << name << " not listed\n" << describe(r);
  }
  EXPECT_CONTAINS(r.out, "search path: " + std::string(QPLAN_BUILD_PLUGIN_DIR));
  EXPECT_NOT_CONTAINS(r.out, "wrong_kind");
}

TEST_F(Cli, PluginsHonoursQplanPluginPathAndReportsBrokenFiles) {
  const RunResult r =
      runQplan({"plugins"}, "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, "wrong_kind");
  EXPECT_CONTAINS(r.out, "grid_env");
  EXPECT_CONTAINS(r.out, "search path: " + std::string(QPLAN_TEST_PLUGIN_DIR) + ":");
  // Broken files are not in the table of usable plugins, but each is listed
  // under "not loadable" with its reason: a listing never omits a file silently.
  const std::string table = r.out.substr(0, r.out.find("not loadable:"));
  ASSERT_NE(r.out.find("not loadable:"), std::string::npos) << describe(r);
  const std::string broken_section = r.out.substr(r.out.find("not loadable:"));
  for (const auto& [broken, reason] : std::vector<std::pair<std::string, std::string>>{
           {"bad_abi", "ABI 999"},
           {"no_symbol", "qplan_plugin_descriptor"},
           {"not_elf", "cannot open"},
           {"null_descriptor", "returned null"},
           {"unknown_kind", "declares the plugin kind 'teleporter'"},
           {"misnamed", "declares itself 'something_else'"},
           {"drifted_headers", "core interface hash"},
           {"drifted_grid_headers", "grid interface hash"},
           {"drifted_crowd_headers", "crowd interface hash"}}) {
    EXPECT_NOT_CONTAINS(table, broken);
    bool found = false;
    for (const auto& line : splitLines(broken_section))
      if (line.find("qplan_" + broken + ".so") != std::string::npos) {
        found = true;
        EXPECT_CONTAINS(line, reason);
      }
    EXPECT_TRUE(found) << broken << " is not reported\n" << describe(r);
  }
}

TEST_F(Cli, PluginsReportsAShadowedBuiltIn) {
  // A copy of sector3 first on QPLAN_PLUGIN_PATH wins the name; the built-in
  // file it hides is listed as shadowed, not dropped.
  const fs::path shadow_dir = dir_.file("shadow");
  fs::create_directories(shadow_dir);
  const std::string builtin = std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_sector3.so";
  fs::copy_file(builtin, shadow_dir / "qplan_sector3.so");
  const RunResult r = runQplan({"plugins"}, "QPLAN_PLUGIN_PATH=" + shellQuote(shadow_dir));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, (shadow_dir / "qplan_sector3.so").string());
  EXPECT_CONTAINS(r.out, "shadowed");
  EXPECT_CONTAINS(r.out, builtin + " (shadowed by " + (shadow_dir / "qplan_sector3.so").string());
}

// ---- qplan check-plugin -------------------------------------------------------

const std::string kNanSensorFile = std::string(QPLAN_TEST_PLUGIN_DIR) + "/qplan_nan_sensor.so";

TEST(CheckPlugin, AGoodPluginPassesEveryCheckWithOneLineEach) {
  const RunResult r = runQplan({"check-plugin", "sector3"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto lines = splitLines(r.out);
  ASSERT_GE(lines.size(), 3u) << describe(r);
  EXPECT_CONTAINS(lines.front(), "checking sensor 'sector3'");
  EXPECT_CONTAINS(lines.front(), std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_sector3.so");
  for (std::size_t i = 1; i + 1 < lines.size(); ++i)
    EXPECT_TRUE(lines[i].rfind("PASS ", 0) == 0 || lines[i].rfind("SKIP ", 0) == 0) << describe(r);
  EXPECT_CONTAINS(r.out, "PASS RawReadingsAlongGridEnvEpisodesAreFiniteAndWithinBounds");
  EXPECT_CONTAINS(lines.back(), "0 failed");
  EXPECT_CONTAINS(lines.back(), "sector3 passed its checks");
  EXPECT_EQ(r.err, "");
}

TEST(CheckPlugin, RefusesASensorThatReadsNanByNameAndByPath) {
  for (const bool by_path : {false, true}) {
    SCOPED_TRACE(by_path ? "by path" : "by name");
    const RunResult r = by_path ? runQplan({"check-plugin", kNanSensorFile})
                                : runQplan({"check-plugin", "nan_sensor"}, kTestPluginPath);
    EXPECT_EQ(r.exit_code, 5) << describe(r);
    EXPECT_CONTAINS(r.out, "checking sensor 'nan_sensor'");
    EXPECT_CONTAINS(r.out, kNanSensorFile);
    // The check, the feature and the value.
    const std::string line =
        lineStartingWith(r.out, "FAIL RawReadingsAlongGridEnvEpisodesAreFiniteAndWithinBounds: ");
    EXPECT_CONTAINS(line, "feature 1 'goal_bearing' = nan") << describe(r);
    EXPECT_CONTAINS(line, "grid_env") << describe(r);
    EXPECT_CONTAINS(
        lineStartingWith(r.out, "FAIL MeasureStaysWithinDeclaredBoundsOnRandomGridPoses"),
        "feature 1 'goal_bearing' = nan")
        << describe(r);
    EXPECT_CONTAINS(r.out, "PASS SpecIsConsistent");
    EXPECT_CONTAINS(splitLines(r.out).back(), "2 failed");
    EXPECT_CONTAINS(splitLines(r.out).back(), "nan_sensor FAILED its checks");
  }
}

TEST(CheckPlugin, AFileNamedOtherThanItsDeclaredNameFails) {
  // qplan finds plugins by file name; a file that declares another name can
  // never be loaded by name, so checking it by path must not pass.
  const std::string file = std::string(QPLAN_TEST_PLUGIN_DIR) + "/qplan_misnamed.so";
  const RunResult r = runQplan({"check-plugin", file});
  EXPECT_EQ(r.exit_code, 5) << describe(r);
  EXPECT_CONTAINS(lineStartingWith(r.out, "FAIL FileNameMatchesTheDeclaredName"),
                  "declares itself 'something_else'");
  // A correctly named file passes that check.
  const RunResult good =
      runQplan({"check-plugin", std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_sector3.so"});
  EXPECT_EQ(good.exit_code, 0) << describe(good);
  EXPECT_EQ(lineStartingWith(good.out, "PASS FileNameMatchesTheDeclaredName"),
            "PASS FileNameMatchesTheDeclaredName");
}

TEST(CheckPlugin, RunsTheChecksOfEachKindWithOverrides) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"check-plugin", "grid_env", "--set", "sensor.plugin=ego_patch", "--set",
        "generator=sparse"},
       "checking environment 'grid_env'"},
      {{"check-plugin", "double_q_tabular"}, "checking policy 'double_q_tabular'"},
      {{"check-plugin", std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_replay_per.so", "--set",
        "variant=rank"},
       "checking replay_buffer 'replay_per'"},
  };
  for (const auto& [args, first_line] : cases) {
    const RunResult r = runQplan(args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    EXPECT_CONTAINS(r.out, first_line);
    EXPECT_CONTAINS(r.out, "PASS RejectsUnknownParams");
  }
}

TEST(CheckPlugin, LoadErrorsKeepExitCode3AndBadOverridesExitCode2) {
  const RunResult missing = runQplan({"check-plugin", "no_such_plugin"});
  EXPECT_EQ(missing.exit_code, 3) << describe(missing);
  EXPECT_CONTAINS(missing.err, "no plugin named 'no_such_plugin'");
  const RunResult abi =
      runQplan({"check-plugin", std::string(QPLAN_TEST_PLUGIN_DIR) + "/qplan_bad_abi.so"});
  EXPECT_EQ(abi.exit_code, 3) << describe(abi);
  EXPECT_CONTAINS(abi.err, "rebuild the plugin");
  const RunResult no_file = runQplan({"check-plugin", "/nonexistent/qplan_x.so"});
  EXPECT_EQ(no_file.exit_code, 3) << describe(no_file);
  EXPECT_CONTAINS(no_file.err, "/nonexistent/qplan_x.so");
  const RunResult unknown_key = runQplan({"check-plugin", "sector3", "--set", "no_such_key=1"});
  EXPECT_EQ(unknown_key.exit_code, 2) << describe(unknown_key);
  EXPECT_CONTAINS(unknown_key.err, "no_such_key");
  const RunResult bad_syntax = runQplan({"check-plugin", "sector3", "--set", "no_equals_sign"});
  EXPECT_EQ(bad_syntax.exit_code, 2) << describe(bad_syntax);
  for (const RunResult* r : {&missing, &abi, &no_file, &unknown_key, &bad_syntax})
    EXPECT_EQ(r->out, "") << "no check ran\n" << describe(*r);
}

// ---- special files on the search path (issue #20) ----------------------------

/// A search-path folder holding a FIFO, a folder and a link to a device, each
/// under a plugin's file name. Commands run under `timeout`, so a hang fails
/// the test with exit 124 instead of stopping the suite.
class SpecialPluginFiles : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    path_ = dir_.path().string() + "/plugins";
    fs::create_directories(path_ + "/qplan_dir.so");
    ASSERT_EQ(::mkfifo((path_ + "/qplan_zzz.so").c_str(), 0600), 0);
    fs::create_symlink("/dev/zero", path_ + "/qplan_dev.so");
    env_ = "QPLAN_PLUGIN_PATH=" + shellQuote(path_) + " timeout 60";
  }
  std::string path_, env_;
};

TEST_F(SpecialPluginFiles, PluginsListsFifosFoldersAndDevicesAsNotLoadableWithoutHanging) {
  const RunResult r = runQplan({"plugins"}, env_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  ASSERT_NE(r.out.find("not loadable:"), std::string::npos) << describe(r);
  const std::string broken = r.out.substr(r.out.find("not loadable:"));
  for (const auto& [file, found] :
       std::vector<std::pair<std::string, std::string>>{{"qplan_zzz.so", "a FIFO"},
                                                        {"qplan_dir.so", "a directory"},
                                                        {"qplan_dev.so", "a device"}}) {
    bool listed = false;
    for (const auto& line : splitLines(broken))
      if (line.find(path_ + "/" + file) != std::string::npos) {
        listed = true;
        EXPECT_CONTAINS(line, found);
      }
    EXPECT_TRUE(listed) << file << " is not listed\n" << describe(r);
  }
  EXPECT_CONTAINS(r.out, "grid_env");  // the real plugins still load
}

TEST_F(SpecialPluginFiles, CheckPluginRefusesAFifoOrADeviceWithExitThree) {
  for (const auto& [file, found] :
       std::vector<std::pair<std::string, std::string>>{{"qplan_zzz.so", "a FIFO"},
                                                        {"qplan_dev.so", "a device"},
                                                        {"qplan_dir.so", "a directory"}}) {
    const RunResult r = runQplan({"check-plugin", path_ + "/" + file}, env_);
    EXPECT_EQ(r.exit_code, 3) << describe(r);
    EXPECT_CONTAINS(r.err, path_ + "/" + file);
    EXPECT_CONTAINS(r.err, found);
  }
}

TEST_F(SpecialPluginFiles, TrainWithAMisspeltPluginListsTheOthersWithoutHanging) {
  const std::string bad =
      writeConfig("bad_plugin.yaml",
                  replaceLine(config_text_, "  plugin: double_bp_q", "  plugin: double_bq_q"));
  const RunResult r =
      runQplan({"train", bad, "--out", dir_.path().string() + "/run", "--quiet"}, env_);
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_CONTAINS(r.err, "no plugin named 'double_bq_q'");
  EXPECT_CONTAINS(r.err, "double_bp_q");
}

TEST_F(SpecialPluginFiles, AFifoUnderAPluginsNameFirstOnThePathIsRefusedNotSkipped) {
  ASSERT_EQ(::mkfifo((path_ + "/qplan_grid_env.so").c_str(), 0600), 0);
  const RunResult r =
      runQplan({"train", config_, "--out", dir_.path().string() + "/run", "--quiet"}, env_);
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_CONTAINS(r.err, path_ + "/qplan_grid_env.so");
  EXPECT_CONTAINS(r.err, "a FIFO");
  EXPECT_FALSE(fs::exists(dir_.path().string() + "/run"));
  const RunResult listing = runQplan({"plugins"}, env_);
  EXPECT_EQ(listing.exit_code, 0) << describe(listing);
  EXPECT_CONTAINS(listing.out.substr(listing.out.find("not loadable:")),
                  path_ + "/qplan_grid_env.so");
}

// ---- a policy that does not learn (plugin ABI 4: Policy without Learner) -------

TEST_F(Cli, APolicyThatDoesNotLearnEvaluatesWithoutWeightsAndIsNotTrained) {
  const std::string config = writeConfig("straight.yaml", straightAheadConfig(config_text_));
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string dump = dir_.file("episodes.jsonl");
  const RunResult eval = runQplan(
      {"eval", config, "--episodes", "30", "--seed", "7", "--json", "--dump-episodes", dump}, env);
  ASSERT_EQ(eval.exit_code, 0) << describe(eval);
  const auto report = nlohmann::json::parse(eval.out);
  EXPECT_EQ(report["episodes"], 30);
  // The same seed gives the same episodes (a scripted policy is deterministic).
  const std::string first = readFile(dump);
  ASSERT_EQ(runQplan({"eval", config, "--episodes", "30", "--seed", "7", "--json",
                      "--dump-episodes", dump},
                     env)
                .exit_code,
            0);
  EXPECT_EQ(readFile(dump), first);
  // Training it is a config error naming the policy's plugin line.
  const RunResult train =
      runQplan({"train", config, "--out", dir_.path().string() + "/run", "--quiet"}, env);
  EXPECT_EQ(train.exit_code, 2) << describe(train);
  EXPECT_CONTAINS(train.err, "does not learn");
  EXPECT_CONTAINS(train.err, "policy.plugin");
  EXPECT_FALSE(fs::exists(dir_.path().string() + "/run"));
  // A policy that learns still needs --weights to be evaluated: a usage error.
  const RunResult no_weights = runQplan({"eval", config_, "--episodes", "5"});
  EXPECT_EQ(no_weights.exit_code, 64) << describe(no_weights);
  EXPECT_CONTAINS(no_weights.err, "--weights is required");
}

// ---- qplan train -------------------------------------------------------------

TEST_F(Cli, UnknownPluginNameListsTheAvailableOnes) {
  const std::string bad =
      writeConfig("bad_plugin.yaml",
                  replaceLine(config_text_, "  plugin: double_bp_q", "  plugin: no_such_policy"));
  const RunResult r = expectTrainFails(
      bad, {bad, "no_such_policy", "double_bp_q", "sector3", "grid_env", "replay_uniform"});
  EXPECT_EQ(r.exit_code, 3) << "plugin errors exit with 3";
  EXPECT_CONTAINS(r.err, bad + ":" + std::to_string(lineOf(config_text_, "  plugin: double_bp_q")));
}

TEST_F(Cli, PluginOfTheWrongKindIsAPluginError) {
  const std::string bad = writeConfig(
      "wrong_kind.yaml", replaceLine(config_text_, "  plugin: double_bp_q", "  plugin: sector3"));
  const RunResult r = expectTrainFails(bad, {bad, "sector3", "policy"});
  EXPECT_EQ(r.exit_code, 3);
}

TEST_F(Cli, BrokenPluginsNameTheConfigLineAndTheDefect) {
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const int sensor_line = lineOf(config_text_, "    plugin: sector3");
  // A sensor built against another ABI.
  const std::string abi = writeConfig(
      "bad_abi.yaml", replaceLine(config_text_, "    plugin: sector3", "    plugin: bad_abi"));
  const RunResult r_abi = expectTrainFails(
      abi, {abi + ":" + std::to_string(sensor_line), "bad_abi", "999", "rebuild"}, {}, env);
  EXPECT_EQ(r_abi.exit_code, 3);
  // A sensor whose configure() throws std::runtime_error("boom").
  const std::string boom = writeConfig("boom.yaml", replaceLine(config_text_, "    plugin: sector3",
                                                                "    plugin: throws_in_configure"));
  const RunResult r_boom = expectTrainFails(boom, {boom, "throws_in_configure", "boom"}, {}, env);
  EXPECT_EQ(r_boom.exit_code, 3);
}

// A ConfigError thrown by a plugin built with hidden visibility (what
// qplan_add_plugin sets) used to crash qplan (exit 139): the plugin's library
// was unloaded while its exception still propagated.
TEST_F(Cli, ConfigErrorFromAPluginIsReportedNotACrash) {
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig(
      "config_error.yaml", replaceLine(config_text_, "    plugin: sector3",
                                       "    plugin: throws_in_configure\n    config_error: true"));
  const RunResult r = expectTrainFails(bad, {bad, "config_error: requested by the test"}, {}, env);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
}

TEST_F(Cli, SensorWithoutTheRolesTheRewardNeedsIsRefused) {
  // grid_env's reward reads the goal distance by role, never "feature 3".
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig("roleless.yaml", withSensor("roleless_sensor"));
  const RunResult r =
      expectTrainFails(bad, {bad, "role 'goal_distance'", "its roles: none"}, {}, env);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
}

TEST_F(Cli, NonFiniteSensorReadingStopsTraining) {
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig("nan.yaml", withSensor("nan_reading"));
  const std::string out = dir_.file("nan_run");
  const RunResult r = runQplan({"train", bad, "--out", out, "--quiet"}, env);
  EXPECT_EQ(r.exit_code, 6) << describe(r);
  for (const char* needle :
       {"non-finite observation", "nan_reading", "feature 1 'b' = nan", "round 1", "check-plugin"})
    EXPECT_CONTAINS(r.err, needle) << describe(r);
  EXPECT_FALSE(fs::exists(fs::path(out) / "weights.qpw"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json"));
}

TEST_F(Cli, PluginBuiltOnDriftedInterfaceHeadersIsRefused) {
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig("drift.yaml", withSensor("drifted_headers"));
  const RunResult r =
      expectTrainFails(bad,
                       {bad, "drifted_headers", "other qplan core interface headers",
                        "core interface hash", "rebuild"},
                       {}, env);
  EXPECT_EQ(r.exit_code, 3) << describe(r);
}

TEST_F(Cli, SummaryRecordsEveryPluginsNameVersionAndFile) {
  const std::string out = dir_.file("provenance");
  trainInto(out);
  const auto plugins = nlohmann::json::parse(readFile(out + "/summary.json")).at("plugins");
  std::map<std::string, std::string> name_of;
  for (const auto& p : plugins) {
    name_of[p.at("role").get<std::string>()] = p.at("name").get<std::string>();
    EXPECT_EQ(p.at("path").get<std::string>(), std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_" +
                                                   p.at("name").get<std::string>() + ".so");
    EXPECT_FALSE(p.at("version").get<std::string>().empty());
    EXPECT_EQ(p.at("interface_hash").get<std::string>().size(), 16u);
  }
  EXPECT_EQ(name_of, (std::map<std::string, std::string>{{"environment", "grid_env"},
                                                         {"environment.sensor", "sector3"},
                                                         {"policy", "double_bp_q"},
                                                         {"replay", "replay_per"}}));
}

TEST_F(Cli, AShadowingPluginIsWarnedAboutAndRecorded) {
  const fs::path shadow_dir = dir_.file("shadow");
  fs::create_directories(shadow_dir);
  const std::string builtin = std::string(QPLAN_BUILD_PLUGIN_DIR) + "/qplan_sector3.so";
  const std::string shadow = (shadow_dir / "qplan_sector3.so").string();
  fs::copy_file(builtin, shadow);
  const std::string out = dir_.file("shadowed_run");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet"},
                               "QPLAN_PLUGIN_PATH=" + shellQuote(shadow_dir));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.err,
                  "plugin 'sector3' is loaded from " + shadow + ", which shadows " + builtin);
  bool recorded = false;
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  for (const auto& p : summary.at("plugins"))
    if (p.at("name") == "sector3") {
      recorded = true;
      EXPECT_EQ(p.at("path").get<std::string>(), shadow);
    }
  EXPECT_TRUE(recorded);
}

}  // namespace
