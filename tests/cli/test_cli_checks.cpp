// `qplan check-plugin` against plugins that crash, hang, lie about their
// roles or their coverage, or allocate: each check runs in a child process,
// --config checks with a run's params, roles are checked for meaning, and the
// allocation checks run in qplan_check_allocations (docs/plugins.md,
// "Checking a plugin").
#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;

const std::string kTestDir = QPLAN_TEST_PLUGIN_DIR;
const std::string kCrashSensor = kTestDir + "/qplan_crash_sensor.so";
const std::string kRecentReplay = kTestDir + "/qplan_recent_replay.so";
const std::string kSwappedRoles = kTestDir + "/qplan_swapped_roles.so";
/// A sanitizer would catch the deliberate SIGSEGV and SIGABRT itself.
const std::string kRawSignals =
    "ASAN_OPTIONS=\"${ASAN_OPTIONS:-} handle_segv=0 handle_abort=0\" "
    "TSAN_OPTIONS=\"${TSAN_OPTIONS:-} handle_segv=0 handle_abort=0\"";

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kCountsAllocations = false;
#else
constexpr bool kCountsAllocations = true;
#endif

int linesStartingWith(const std::string& text, const std::string& prefix) {
  int n = 0;
  for (const auto& line : splitLines(text)) n += line.rfind(prefix, 0) == 0;
  return n;
}

// ---- a check in a child process ---------------------------------------------

TEST(CheckPluginIsolation, ACrashIsOneFailedCheckAndTheRunGoesOn) {
  const RunResult r = runQplan({"check-plugin", kCrashSensor}, kRawSignals);
  EXPECT_EQ(r.exit_code, 5) << describe(r);
  const auto lines = splitLines(r.out);
  ASSERT_GE(lines.size(), 4u) << describe(r);
  EXPECT_EQ(linesStartingWith(r.out, "checking sensor 'crash_sensor'"), 1) << describe(r);
  EXPECT_CONTAINS(r.out, "PASS SpecIsConsistent");
  const std::string crashed =
      lineStartingWith(r.out, "FAIL MeasureStaysWithinDeclaredBoundsOnRandomGridPoses: ");
  EXPECT_CONTAINS(crashed, "crashed (SIGSEGV)") << describe(r);
  EXPECT_CONTAINS(crashed, "rebuild it against the installed ones");
  EXPECT_CONTAINS(crashed, "gdb -ex 'set follow-fork-mode child'");
  // Checks after the crashes still run, and pass.
  EXPECT_CONTAINS(r.out, "PASS RejectsUnknownParams");
  // What the child printed comes out whole, in order: right before its check's line.
  int crashes = 0;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (lines[i].rfind("FAIL ", 0) == 0 &&
        lines[i].find("crashed (SIGSEGV)") != std::string::npos) {
      ++crashes;
      EXPECT_EQ(lines[i - 1], "goal_sensor: faulting (segv) in measure") << describe(r);
    }
  EXPECT_GE(crashes, 4) << describe(r);
  EXPECT_CONTAINS(lines.back(), std::to_string(crashes) + " failed");
  EXPECT_CONTAINS(lines.back(), "crash_sensor FAILED its checks");
}

TEST(CheckPluginIsolation, AnAbortAndAnExitAreFailuresNamingHowTheCheckEnded) {
  const RunResult aborted =
      runQplan({"check-plugin", kCrashSensor, "--set", "fault=abort"}, kRawSignals);
  EXPECT_EQ(aborted.exit_code, 5) << describe(aborted);
  EXPECT_CONTAINS(lineStartingWith(aborted.out, "FAIL MeasureIsDeterministic: "),
                  "crashed (SIGABRT)");
  const RunResult exited = runQplan({"check-plugin", kCrashSensor, "--set", "fault=exit"});
  EXPECT_EQ(exited.exit_code, 5) << describe(exited);
  EXPECT_CONTAINS(lineStartingWith(exited.out, "FAIL MeasureIsDeterministic: "),
                  "exited with code 7 before reporting a result");
  EXPECT_CONTAINS(exited.out, "PASS RejectsUnknownParams");
}

TEST(CheckPluginIsolation, AHangIsStoppedAfterTheCheckTimeout) {
  // `timeout` bounds the test should the check timeout not work.
  const RunResult r =
      runQplan({"check-plugin", kCrashSensor, "--set", "fault=hang", "--check-timeout", "0.5"},
               "timeout 120");
  EXPECT_EQ(r.exit_code, 5) << describe(r);
  EXPECT_CONTAINS(lineStartingWith(r.out, "FAIL MeasureIsDeterministic: "),
                  "no result after 0.5 s: the check was stopped")
      << describe(r);
  EXPECT_CONTAINS(r.out, "PASS SpecIsConsistent");
  EXPECT_CONTAINS(r.out, "PASS RejectsUnknownParams");
}

TEST(CheckPluginIsolation, ACrashWhileConfiguringIsAPluginErrorNotACrashOfQplan) {
  const RunResult r =
      runQplan({"check-plugin", kCrashSensor, "--set", "fault_in_configure=true"}, kRawSignals);
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_CONTAINS(r.err, "crashed (SIGSEGV) while being created and configured");
  EXPECT_CONTAINS(r.err, kCrashSensor);
  EXPECT_EQ(r.out, "goal_sensor: faulting (segv) in configure\n") << "no check ran\n"
                                                                  << describe(r);
}

// ---- --config ----------------------------------------------------------------

class CheckPluginConfig : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_.file(name);
    writeFile(path, text);
    return path;
  }
  TempDir dir_{"qplan_check_config"};
};

TEST_F(CheckPluginConfig, ChecksWithTheParamsOfTheConfigsSection) {
  // The config's capacity and claim are used: no capacity injected, and the
  // coverage it claims is checked (and lacking) at capacity 24.
  const std::string config = write("claims.yaml",
                                   "replay:\n  plugin: recent_replay\n  capacity: 24\n"
                                   "  declares_whole_buffer: true\n");
  const RunResult r = runQplan({"check-plugin", kRecentReplay, "--config", config});
  EXPECT_EQ(r.exit_code, 5) << describe(r);
  EXPECT_CONTAINS(r.out, "params: replay of " + config);
  EXPECT_NOT_CONTAINS(r.out, "set by the checker");
  const std::string coverage = lineStartingWith(r.out, "FAIL SampleCoversTheWholeBuffer: ");
  EXPECT_CONTAINS(coverage, "4 of 24 seen") << describe(r);
  EXPECT_CONTAINS(coverage, "capacity=24)");
  EXPECT_CONTAINS(r.out, "PASS SizeAndCapacityContract");
  // --set applies on top of the config.
  const RunResult honest = runQplan(
      {"check-plugin", kRecentReplay, "--config", config, "--set", "declares_whole_buffer=false"});
  EXPECT_EQ(honest.exit_code, 0) << describe(honest);
}

TEST_F(CheckPluginConfig, ChecksAnEnvironmentWithItsConfiguredSensor) {
  const std::string config = write("env.yaml",
                                   "environment:\n  plugin: grid_env\n  width: 9\n  height: 9\n"
                                   "  sensor:\n    plugin: ego_patch\n    patch_radius: 1\n");
  const RunResult r = runQplan({"check-plugin", "grid_env", "--config", config});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, "params: environment of " + config);
  EXPECT_NOT_CONTAINS(r.out, "set by the checker");
  // Without the config the checker chooses the sensor, and says so.
  const RunResult plain = runQplan({"check-plugin", "grid_env", "--set", "width=9", "--set",
                                    "height=9", "--set", "max_steps=20"});
  EXPECT_CONTAINS(plain.out, "set by the checker: sensor.plugin=sector3") << describe(plain);
}

TEST_F(CheckPluginConfig, ChecksAFeatureAugmenterWithItsEntryInEnvironmentAugmenters) {
  const std::string config = write("augmented.yaml",
                                   "environment:\n  plugin: grid_env\n  augmenters:\n"
                                   "    - heading_one_hot\n");
  const RunResult r = runQplan({"check-plugin", "heading_one_hot", "--config", config});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, "params: environment.augmenters of " + config);
  // The entry's values are the augmenter's params, with their file and line.
  const std::string unknown = write("unknown.yaml",
                                    "environment:\n  plugin: grid_env\n  augmenters:\n"
                                    "    - {plugin: heading_one_hot, widthh: 3}\n");
  const RunResult bad = runQplan({"check-plugin", "heading_one_hot", "--config", unknown});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_CONTAINS(bad.err, "widthh") << describe(bad);
  EXPECT_EQ(bad.out, "") << describe(bad);
  // A config that does not run the augmenter says which ones it runs.
  const std::string other = write("other.yaml", "environment:\n  plugin: grid_env\n");
  const RunResult none = runQplan({"check-plugin", "heading_one_hot", "--config", other});
  EXPECT_EQ(none.exit_code, 2) << describe(none);
  EXPECT_CONTAINS(none.err, "other.yaml") << describe(none);
  EXPECT_CONTAINS(none.err, "no feature augmenter, not 'heading_one_hot'") << describe(none);
  EXPECT_EQ(none.out, "") << describe(none);
}

TEST_F(CheckPluginConfig, ErrorsNameTheFileAndTheKey) {
  struct Case {
    std::string file, text;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"bad_value.yaml",
       "replay:\n  plugin: recent_replay\n  capacity: 0\n",
       {"bad_value.yaml:3", "replay.capacity"}},
      {"unknown_key.yaml",
       "replay:\n  plugin: recent_replay\n  capacityy: 5\n",
       {"unknown_key.yaml", "capacityy"}},
      {"other_plugin.yaml",
       "replay:\n  plugin: replay_uniform\n",
       {"other_plugin.yaml:2", "replay.plugin", "'replay_uniform', not 'recent_replay'"}},
      {"no_section.yaml",
       "policy:\n  plugin: double_bp_q\n",
       {"no_section.yaml", "replay: missing"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = write(c.file, c.text);
    const RunResult r = runQplan({"check-plugin", kRecentReplay, "--config", path});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    for (const auto& needle : c.needles) EXPECT_CONTAINS(r.err, needle) << describe(r);
    EXPECT_EQ(r.out, "") << "no check ran\n" << describe(r);
  }
  const RunResult missing =
      runQplan({"check-plugin", kRecentReplay, "--config", dir_.file("none.yaml")});
  EXPECT_EQ(missing.exit_code, 2) << describe(missing);
  EXPECT_CONTAINS(missing.err, dir_.file("none.yaml"));
}

// ---- roles -------------------------------------------------------------------

TEST(CheckPluginRoles, AGoalDistanceRoleOnTheBearingFeatureFails) {
  const RunResult r = runQplan({"check-plugin", kSwappedRoles});
  EXPECT_EQ(r.exit_code, 5) << describe(r);
  const std::string line =
      lineStartingWith(r.out, "FAIL GoalRolesReadTheGoalsDistanceAndBearing: ");
  EXPECT_CONTAINS(line, "feature 1 'goal_bearing' has role goal_distance and reads ")
      << describe(r);
  EXPECT_CONTAINS(line, "but |goal - pose| / step = ");
  EXPECT_CONTAINS(line, "feature 2 'goal_distance' has role goal_bearing");
  // Every bound holds: only the meaning is wrong, which grid_env's reward,
  // divided by a "distance" of 0, shows too.
  EXPECT_CONTAINS(r.out, "PASS MeasureStaysWithinDeclaredBoundsOnRandomGridPoses");
  EXPECT_CONTAINS(
      lineStartingWith(r.out, "FAIL RawReadingsAlongGridEnvEpisodesAreFiniteAndWithinBounds: "),
      "grid_env's reward (eq. 8 shaping) is ");
  EXPECT_CONTAINS(splitLines(r.out).back(), "2 failed");
}

TEST_F(Cli, ANonFiniteRewardNamesTheFeaturesItRead) {
  // The goal distance the reward divides by is the bearing, 0 whenever the
  // goal is straight ahead.
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig("swapped.yaml", withSensor("swapped_roles"));
  const std::string out = dir_.file("swapped_run");
  const RunResult r = runQplan({"train", bad, "--out", out, "--quiet"}, env);
  EXPECT_EQ(r.exit_code, 6) << describe(r);
  for (const char* needle :
       {"training stopped: environment 'grid_env' with sensor 'swapped_roles'",
        "grid_env's reward (eq. 8 shaping) is ", "goal_distance, feature 1 'goal_bearing' = ",
        "obstacle_distance feature 0 'obstacle_ahead' = ", "round 1, training episode ",
        "qplan check-plugin swapped_roles"})
    EXPECT_CONTAINS(r.err, needle) << describe(r);
  EXPECT_FALSE(fs::exists(fs::path(out) / "weights.qpw"));
}

// ---- replay coverage and injected params --------------------------------------

TEST(CheckPluginReplay, ABufferThatSamplesItsNewestEntriesDeclaresItAndPasses) {
  const RunResult r = runQplan({"check-plugin", kRecentReplay});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, "set by the checker: capacity=16 (");
  EXPECT_CONTAINS(lineStartingWith(r.out, "SKIP SampleCoversTheWholeBuffer: "),
                  "does not declare specs().samples_whole_buffer");
  // Claiming coverage it lacks fails, naming the capacity the checker set.
  const RunResult lying =
      runQplan({"check-plugin", kRecentReplay, "--set", "declares_whole_buffer=true"});
  EXPECT_EQ(lying.exit_code, 5) << describe(lying);
  EXPECT_CONTAINS(lineStartingWith(lying.out, "FAIL SampleCoversTheWholeBuffer: "),
                  "4 of 16 seen in 50 batches of 16 from a full buffer (capacity=16, set by the "
                  "checker)");
  // A capacity given is not injected.
  const RunResult given = runQplan({"check-plugin", kRecentReplay, "--set", "capacity=16"});
  EXPECT_NOT_CONTAINS(given.out, "set by the checker");
}

// ---- allocation checks in qplan_check_allocations ----------------------------

TEST(CheckPluginAllocations, RunInTheAllocationCheckerBesideQplan) {
  const std::string checker =
      (fs::path(QPLAN_BINARY).parent_path() / "qplan_check_allocations").string();
  const RunResult r = runQplan({"check-plugin", kRecentReplay, "--set", "allocates=true"});
  EXPECT_CONTAINS(r.out, "allocation checks: " + checker) << describe(r);
  if (kCountsAllocations) {
    EXPECT_EQ(r.exit_code, 5) << describe(r);
    EXPECT_CONTAINS(lineStartingWith(r.out, "FAIL SampleDoesNotAllocateOnceTheBatchIsSized: "),
                    "allocated 40 times")
        << describe(r);
    const RunResult clean = runQplan({"check-plugin", kRecentReplay});
    EXPECT_CONTAINS(clean.out, "PASS SampleDoesNotAllocateOnceTheBatchIsSized") << describe(clean);
  } else {
    EXPECT_CONTAINS(lineStartingWith(r.out, "SKIP SampleDoesNotAllocateOnceTheBatchIsSized: "),
                    "allocation counting unavailable");
  }
  // The checker alone gives the same verdict.
  const std::string command = shellQuote(checker) + " " + shellQuote(kRecentReplay) +
                              " SampleDoesNotAllocateOnceTheBatchIsSized --set allocates=true";
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, kCountsAllocations ? 5 : 0) << command;
}

TEST(CheckPluginAllocations, WithoutTheCheckerTheyAreSkippedSayingWhy) {
  const RunResult r = runQplan({"check-plugin", "double_q_tabular"},
                               "QPLAN_ALLOCATION_CHECKER=/nonexistent/checker");
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(lineStartingWith(r.out, "SKIP LearnAndActDoNotAllocateOnceWarmedUp: "),
                  "no qplan_check_allocations (looked for /nonexistent/checker")
      << describe(r);
}

}  // namespace
