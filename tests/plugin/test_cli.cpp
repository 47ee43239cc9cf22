// The `qplan` command as a user runs it: real binary, real plugins, configs
// in a temporary folder (configs/paper/empty.yaml with a tiny budget).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::TempDir;
using qplan_test::writeFile;

const std::string kQplan = QPLAN_BINARY;
const std::string kPaperConfig = std::string(QPLAN_SOURCE_DIR) + "/configs/paper/empty.yaml";

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  std::string command;
};

/// Runs qplan with `args`; `env` is prepended as VAR=value assignments.
RunResult runQplan(const std::vector<std::string>& args, const std::string& env = "") {
  static int counter = 0;
  TempDir capture("qplan_cli_capture");
  const std::string out = capture.file("out" + std::to_string(counter) + ".txt");
  const std::string err = capture.file("err" + std::to_string(counter++) + ".txt");
  RunResult r;
  r.command = env.empty() ? "" : env + " ";
  r.command += shellQuote(kQplan);
  for (const auto& a : args) r.command += " " + shellQuote(a);
  const int status = std::system(
      (r.command + " >" + shellQuote(out) + " 2>" + shellQuote(err) + " </dev/null").c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

std::string describe(const RunResult& r) {
  return "command: " + r.command + "\nexit code: " + std::to_string(r.exit_code) +
         "\n--- stdout ---\n" + r.out + "--- stderr ---\n" + r.err;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// Replaces the one line starting with `prefix` by `replacement` (or removes
/// it when `replacement` is empty); fails the test unless exactly one matches.
std::string replaceLine(const std::string& yaml, const std::string& prefix,
                        const std::optional<std::string>& replacement) {
  auto lines = splitLines(yaml);
  int matches = 0;
  std::vector<std::string> out;
  for (const auto& l : lines) {
    if (l.rfind(prefix, 0) == 0) {
      ++matches;
      if (replacement) out.push_back(*replacement);
    } else {
      out.push_back(l);
    }
  }
  EXPECT_EQ(matches, 1) << "configs/paper/empty.yaml: expected one line starting with '" << prefix
                        << "'";
  return joinLines(out);
}

/// Inserts `line` right after the one starting with `after`.
std::string insertAfter(const std::string& yaml, const std::string& after,
                        const std::string& line) {
  std::vector<std::string> out;
  int matches = 0;
  for (const auto& l : splitLines(yaml)) {
    out.push_back(l);
    if (l.rfind(after, 0) == 0) {
      ++matches;
      out.push_back(line);
    }
  }
  EXPECT_EQ(matches, 1) << "no unique line starting with '" << after << "'";
  return joinLines(out);
}

/// 1-based number of the line starting with `prefix`.
int lineOf(const std::string& yaml, const std::string& prefix) {
  const auto lines = splitLines(yaml);
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return static_cast<int>(i) + 1;
  ADD_FAILURE() << "no line starting with " << prefix;
  return -1;
}

/// The paper config with a budget that trains in well under a second.
std::string tinyConfigText() {
  std::string yaml = readFile(kPaperConfig);
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"episodes", "30"},
                                                        {"start_step", "200"},
                                                        {"batch_size", "32"},
                                                        {"learn_step", "10"},
                                                        {"eval_episodes", "5"},
                                                        {"test_episodes", "20"}})
    yaml = replaceLine(yaml, "  " + key + ":", "  " + key + ": " + value);
  return yaml;
}

bool noPartialFilesIn(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".partial") != std::string::npos)
      return false;
  }
  return true;
}

std::vector<std::vector<std::string>> readCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : splitLines(text)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

/// metrics.csv without its wall_seconds column (the only non-deterministic one).
std::string withoutWallSeconds(const std::string& csv) {
  std::string out;
  for (auto& row : readCsv(csv)) {
    EXPECT_FALSE(row.empty());
    if (!row.empty()) row.pop_back();
    for (const auto& f : row) out += f + ",";
    out += "\n";
  }
  return out;
}

class Cli : public ::testing::Test {
 protected:
  /// The tiny config with its sensor section replaced by `plugin` alone.
  std::string withSensor(const std::string& plugin) const {
    std::string yaml = replaceLine(config_text_, "    plugin: sector3", "    plugin: " + plugin);
    yaml = replaceLine(yaml, "    range:", std::nullopt);
    return replaceLine(yaml, "    goal_distance_max:", std::nullopt);
  }
  static void SetUpTestSuite() {
    unsetenv("QPLAN_PLUGIN_PATH");  // only the build tree's plugins
  }
  void SetUp() override {
    config_text_ = tinyConfigText();
    config_ = dir_.file("tiny.yaml");
    writeFile(config_, config_text_);
  }
  /// Writes `text` as a config and returns its path.
  std::string writeConfig(const std::string& name, const std::string& text) {
    const std::string path = dir_.file(name);
    writeFile(path, text);
    return path;
  }
  /// Trains the tiny config into `out` and expects success.
  void trainInto(const std::string& out, const std::string& config = "",
                 const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"train", config.empty() ? config_ : config, "--out", out,
                                  "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runQplan(args);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  const std::string& trainedWeights() {
    if (weights_.empty()) {
      trainInto(dir_.file("trained"));
      weights_ = dir_.file("trained/weights.qpw");
    }
    return weights_;
  }
  nlohmann::json evalJson(const std::vector<std::string>& extra = {},
                          const std::string& seed = "3") {
    std::vector<std::string> args{"eval", config_,  "--weights", trainedWeights(), "--episodes",
                                  "20",   "--seed", seed,        "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runQplan(args);
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    try {
      return nlohmann::json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not one JSON object: " << e.what() << "\n" << describe(r);
      return nlohmann::json::object();
    }
  }
  /// Expects qplan to fail on `config` with messages containing `needles`,
  /// without leaving an output folder behind.
  RunResult expectTrainFails(const std::string& config, const std::vector<std::string>& needles,
                             const std::vector<std::string>& extra = {},
                             const std::string& env = "") {
    const std::string out = dir_.file("failed_out");
    std::vector<std::string> args{"train", config, "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runQplan(args, env);
    EXPECT_NE(r.exit_code, 0) << describe(r);
    for (const auto& n : needles) EXPECT_CONTAINS(r.err, n) << describe(r);
    EXPECT_FALSE(fs::exists(out)) << "a failed run left " << out << " behind\n" << describe(r);
    EXPECT_EQ(r.out, "") << "nothing on stdout for a failed run";
    return r;
  }

  TempDir dir_{"qplan_cli"};
  std::string config_text_;
  std::string config_;
  std::string weights_;
};

// ---- qplan plugins ----------------------------------------------------------

TEST_F(Cli, PluginsListsTheRealPluginsWithKinds) {
  const RunResult r = runQplan({"plugins"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  for (const auto& [name, kind] :
       std::vector<std::pair<std::string, std::string>>{{"sector3", "sensor"},
                                                        {"ego_patch", "sensor"},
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
           {"misnamed", "declares itself 'something_else'"},
           {"drifted_headers", "interface headers"}}) {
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

const std::string kTestPluginPath = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
const std::string kNanSensorFile = std::string(QPLAN_TEST_PLUGIN_DIR) + "/qplan_nan_sensor.so";

/// The line of `text` that starts with `prefix`, or "".
std::string lineStartingWith(const std::string& text, const std::string& prefix) {
  for (const auto& line : splitLines(text))
    if (line.rfind(prefix, 0) == 0) return line;
  return "";
}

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

// ---- qplan train -------------------------------------------------------------

TEST_F(Cli, TrainWritesWeightsConfigMetricsAndSummary) {
  const std::string out = dir_.file("run");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  for (const char* f : {"weights.qpw", "config.yaml", "metrics.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  EXPECT_TRUE(noPartialFilesIn(out));
  EXPECT_CONTAINS(r.out, out + "/weights.qpw");

  const auto rows = readCsv(readFile(out + "/metrics.csv"));
  ASSERT_GE(rows.size(), 2u) << "a header and at least one round";
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"round", "learn_calls", "env_steps", "episodes", "epsilon",
                                      "eval_success_rate", "mean_loss", "wall_seconds"}));
  long previous_calls = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 8u) << "row " << i;
    EXPECT_EQ(std::stol(rows[i][0]), static_cast<long>(i)) << "rounds count from 1";
    const long calls = std::stol(rows[i][1]);
    EXPECT_EQ(calls, previous_calls + 10) << "learn_step 10 calls per round";
    previous_calls = calls;
    EXPECT_GE(std::stod(rows[i][4]), 0.0);
    EXPECT_LE(std::stod(rows[i][4]), 1.0);
    EXPECT_GE(std::stod(rows[i][5]), 0.0);
    EXPECT_LE(std::stod(rows[i][5]), 1.0);
    EXPECT_TRUE(std::isfinite(std::stod(rows[i][6])));
  }

  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary.at("seed"), 1);
  EXPECT_EQ(summary.at("rounds").get<std::size_t>(), rows.size() - 1);
  const long best_round = summary.at("best_round").get<long>();
  EXPECT_TRUE(best_round == -1 || (best_round >= 1 && best_round < static_cast<long>(rows.size())))
      << best_round;
  EXPECT_EQ(summary.at("test").at("episodes"), 20);
  EXPECT_EQ(summary.at("test_seed"), 0);

  // The config as used names the plugins and carries the defaults filled in.
  const std::string used = readFile(out + "/config.yaml");
  for (const char* s : {"grid_env", "sector3", "double_bp_q", "replay:", "learn_calls_per_round"})
    EXPECT_CONTAINS(used, s);
  // ... under the self-explaining names, not the paper's aliases the config used.
  for (const char* paper_name :
       {"learn_step", "start_step", "replace_size", " epsilon:", " increment:"})
    EXPECT_EQ(used.find(paper_name), std::string::npos) << paper_name << " in\n" << used;
}

TEST_F(Cli, SummaryLearnCallsCountTheWholeRun) {
  // summary.json puts learn_calls beside rounds and env_steps: the run's
  // totals. With keep_best the kept weights may come from an earlier round,
  // but the run still made every learning call that metrics.csv shows.
  trainInto(dir_.file("run"));
  const auto rows = readCsv(readFile(dir_.file("run/metrics.csv")));
  ASSERT_GE(rows.size(), 2u);
  const long last_row_calls = std::stol(rows.back()[1]);
  const auto summary = nlohmann::json::parse(readFile(dir_.file("run/summary.json")));
  const long calls = summary.at("learn_calls").get<long>();
  // Calls after the last full round are counted but make no row (learn_step 10).
  EXPECT_GE(calls, last_row_calls) << "summary.json: " << summary.dump();
  EXPECT_LT(calls, last_row_calls + 10) << "summary.json: " << summary.dump();
}

TEST_F(Cli, TrainTwiceWithTheSameSeedIsByteIdentical) {
  trainInto(dir_.file("a"));
  trainInto(dir_.file("b"));
  EXPECT_EQ(readFile(dir_.file("a/weights.qpw")), readFile(dir_.file("b/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("a/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("b/metrics.csv"))));
  EXPECT_EQ(readFile(dir_.file("a/config.yaml")), readFile(dir_.file("b/config.yaml")));
  // ... and another seed trains something else.
  trainInto(dir_.file("c"), "", {"--set", "seed=2"});
  EXPECT_NE(readFile(dir_.file("a/weights.qpw")), readFile(dir_.file("c/weights.qpw")));
}

TEST_F(Cli, PaperNamesAndQplanNamesTrainBitIdentically) {
  // configs/paper/ keeps the paper's names (replace_size, epsilon, start_step,
  // learn_step); the same config under qplan's names trains the same run.
  std::string qplan_names =
      replaceLine(config_text_, "  replace_size:", "  target_update_period: 20");
  qplan_names =
      replaceLine(qplan_names, "  epsilon:",
                  "  greedy_probability: {start: 0.0, end: 0.95, increment_per_learn_call: 0.001}");
  qplan_names = replaceLine(qplan_names, "  start_step:", "  roaming_steps: 200");
  qplan_names = replaceLine(qplan_names, "  learn_step:", "  learn_calls_per_round: 10");
  trainInto(dir_.file("paper"));
  trainInto(dir_.file("qplan"), writeConfig("qplan_names.yaml", qplan_names));
  EXPECT_EQ(readFile(dir_.file("paper/weights.qpw")), readFile(dir_.file("qplan/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("paper/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("qplan/metrics.csv"))));
  // Both configs as used spell every key the same way.
  EXPECT_EQ(readFile(dir_.file("paper/config.yaml")), readFile(dir_.file("qplan/config.yaml")));
}

TEST_F(Cli, OverridesWorkUnderEitherName) {
  // --set with the paper's name over a config with qplan's name, and back.
  const std::string qplan_names =
      writeConfig("qplan_names.yaml",
                  replaceLine(config_text_, "  learn_step:", "  learn_calls_per_round: 10"));
  trainInto(dir_.file("alias_over_canonical"), qplan_names, {"--set", "training.learn_step=7"});
  trainInto(dir_.file("canonical_over_alias"), "", {"--set", "training.learn_calls_per_round=7"});
  const auto rows = readCsv(readFile(dir_.file("alias_over_canonical/metrics.csv")));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[1][1], "7") << "the first round ends after 7 learning calls";
  EXPECT_EQ(readFile(dir_.file("alias_over_canonical/weights.qpw")),
            readFile(dir_.file("canonical_over_alias/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("alias_over_canonical/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("canonical_over_alias/metrics.csv"))));
}

TEST_F(Cli, APaperNameBesideItsQplanNameIsRejectedWithBothLines) {
  const std::string text =
      insertAfter(config_text_, "  learn_step:", "  learn_calls_per_round: 10");
  const std::string both = writeConfig("both.yaml", text);
  const RunResult r = expectTrainFails(
      both, {both + ":" + std::to_string(lineOf(text, "  learn_step:")), "training.learn_step",
             both + ":" + std::to_string(lineOf(text, "  learn_calls_per_round:")),
             "training.learn_calls_per_round"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, TheConfigAsUsedReproducesTheRun) {
  trainInto(dir_.file("first"));
  // config.yaml is itself a complete config: training from it gives the same weights.
  trainInto(dir_.file("second"), dir_.file("first/config.yaml"));
  EXPECT_EQ(readFile(dir_.file("first/weights.qpw")), readFile(dir_.file("second/weights.qpw")));
  EXPECT_EQ(readFile(dir_.file("first/config.yaml")), readFile(dir_.file("second/config.yaml")));
}

// ---- qplan eval ---------------------------------------------------------------

TEST_F(Cli, EvalJsonHasTheDocumentedKeysAndConsistentNumbers) {
  const nlohmann::json j = evalJson();
  ASSERT_TRUE(j.is_object());
  for (const char* key :
       {"episodes", "success_rate", "success_ci95", "collision_rate", "truncation_rate",
        "deadlock_rate", "path_length_mean", "path_ratio_mean", "wall_seconds"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  if (::testing::Test::HasFailure()) return;
  EXPECT_EQ(j["episodes"], 20);
  ASSERT_TRUE(j["success_ci95"].is_array());
  ASSERT_EQ(j["success_ci95"].size(), 2u);
  ASSERT_TRUE(j["success_ci95"][0].is_number() && j["success_ci95"][1].is_number());
  const double rate = j["success_rate"];
  const double lo = j["success_ci95"][0], hi = j["success_ci95"][1];
  EXPECT_LE(0.0, lo);
  EXPECT_LE(lo, rate);
  EXPECT_LE(rate, hi);
  EXPECT_LE(hi, 1.0);
  const double total = rate + j["collision_rate"].get<double>() +
                       j["truncation_rate"].get<double>() + j["deadlock_rate"].get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12) << "every episode ends in exactly one way: " << j.dump();
  for (const char* key : {"success_rate", "collision_rate", "truncation_rate", "deadlock_rate"}) {
    const double v = j[key];
    EXPECT_DOUBLE_EQ(v * 20, std::round(v * 20)) << key << " is not a count out of 20";
  }
  if (rate > 0) {
    EXPECT_GE(j["path_ratio_mean"].get<double>(), 1.0 - 1e-12);
  }
  EXPECT_GE(j["wall_seconds"].get<double>(), 0.0);
}

TEST_F(Cli, EvalIsDeterministicApartFromWallSeconds) {
  nlohmann::json a = evalJson();
  nlohmann::json b = evalJson();
  ASSERT_TRUE(a.contains("wall_seconds") && b.contains("wall_seconds"));
  a.erase("wall_seconds");
  b.erase("wall_seconds");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST_F(Cli, EvalDumpsOneReplayableLinePerEpisode) {
  const std::string dump_a = dir_.file("a.jsonl"), dump_b = dir_.file("b.jsonl");
  const nlohmann::json report = evalJson({"--dump-episodes", dump_a});
  evalJson({"--dump-episodes", dump_b});
  ASSERT_TRUE(fs::is_regular_file(dump_a));
  EXPECT_FALSE(fs::exists(dump_a + ".partial"));
  const std::string text = readFile(dump_a);
  EXPECT_EQ(text, readFile(dump_b)) << "same seed, same episodes";
  const auto lines = splitLines(text);
  ASSERT_EQ(lines.size(), 20u);
  int successes = 0;
  for (const auto& line : lines) {
    const auto e = nlohmann::json::parse(line);
    for (const char* key :
         {"map", "corner_cutting", "start", "goal", "actions", "poses", "outcome"})
      ASSERT_TRUE(e.contains(key)) << key << " missing: " << line;
    EXPECT_EQ(e["poses"].size(), e["actions"].size() + 1);
    EXPECT_EQ(e["poses"][0], e["start"]);
    successes += e["outcome"] == "success";
  }
  EXPECT_DOUBLE_EQ(report["success_rate"].get<double>(), successes / 20.0);
  // Another test seed is another set of tasks.
  const std::string dump_c = dir_.file("c.jsonl");
  evalJson({"--dump-episodes", dump_c}, "4");
  EXPECT_NE(readFile(dump_c), text);
}

// ---- errors: non-zero exit, a message naming the file and the problem, no debris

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

TEST_F(Cli, DivergingTrainingStopsWithTheLoss) {
  const std::string out = dir_.file("diverged");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--set",
                                "environment.reward.r_target=1e300", "--set", "policy.lr=10"});
  EXPECT_EQ(r.exit_code, 6) << describe(r);
  for (const char* needle : {"non-finite", "double_bp_q", "learning call", "diverged"})
    EXPECT_CONTAINS(r.err, needle) << describe(r);
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json"));
}

TEST_F(Cli, PluginBuiltOnDriftedInterfaceHeadersIsRefused) {
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);
  const std::string bad = writeConfig("drift.yaml", withSensor("drifted_headers"));
  const RunResult r = expectTrainFails(
      bad, {bad, "drifted_headers", "other qplan interface headers", "rebuild"}, {}, env);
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

// Issue #10: a rules table that allows no action in any state used to make
// `qplan train` spin for ever (roaming never advanced), or, with no roaming,
// exit 0 after 0 steps.
TEST_F(Cli, MasksThatAllowNoActionStopTrainingWithAConfigError) {
  std::string table = "D_UL,D_U,D_UR,a1,a2,a3\n";
  for (int l = 0; l <= 3; ++l)
    for (int f = 0; f <= 3; ++f)
      for (int r = 0; r <= 3; ++r)
        table += std::to_string(l) + "," + std::to_string(f) + "," + std::to_string(r) + ",0,0,0\n";
  const std::string rules = dir_.file("nothing_allowed.csv");
  writeFile(rules, table);
  for (const char* roaming : {"200", "0"}) {
    const std::string out = dir_.file(std::string("blocked_") + roaming);
    const RunResult r =
        runQplan({"train", config_, "--out", out, "--quiet", "--set", "environment.mask=table1",
                  "--set", "environment.rules_file=" + rules, "--set",
                  std::string("training.start_step=") + roaming});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_CONTAINS(r.err, "environment.mask: no legal action") << describe(r);
    EXPECT_FALSE(fs::exists(fs::path(out) / "weights.qpw")) << describe(r);
    EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json")) << describe(r);
  }
}

// Issue #10: a FIFO given as config (or as its base) blocked for ever, and
// /dev/zero was read until memory ran out.
TEST_F(Cli, SpecialFilesAsConfigOrBaseAreRefusedWithTheirPath) {
  const std::string fifo = dir_.file("config.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const RunResult direct = runQplan({"train", fifo, "--out", dir_.file("fifo_run"), "--quiet"});
  EXPECT_EQ(direct.exit_code, 2) << describe(direct);
  EXPECT_CONTAINS(direct.err, fifo + ": not a regular file") << describe(direct);
  const std::string with_base = writeConfig("with_base.yaml", "base: config.fifo\nseed: 1\n");
  const RunResult base = runQplan({"train", with_base, "--out", dir_.file("base_run"), "--quiet"});
  EXPECT_EQ(base.exit_code, 2) << describe(base);
  EXPECT_CONTAINS(base.err, fifo + ": not a regular file") << describe(base);
  const RunResult zero =
      runQplan({"eval", "/dev/zero", "--weights", "w.qpw", "--episodes", "1", "--json"});
  EXPECT_EQ(zero.exit_code, 2) << describe(zero);
  EXPECT_CONTAINS(zero.err, "/dev/zero: not a regular file") << describe(zero);
}

TEST_F(Cli, MissingRequiredKeyNamesTheSection) {
  const std::string bad =
      writeConfig("no_env_plugin.yaml", replaceLine(config_text_, "  plugin: grid_env", {}));
  const RunResult r = expectTrainFails(bad, {bad, "environment", "plugin", "missing"});
  EXPECT_EQ(r.exit_code, 2) << "config errors exit with 2";
}

TEST_F(Cli, WronglyTypedValueNamesFileLineAndExpectation) {
  const std::string text = replaceLine(config_text_, "  lr:", "  lr: \"abc\"");
  const std::string bad = writeConfig("bad_lr.yaml", text);
  const RunResult r = expectTrainFails(
      bad, {bad + ":" + std::to_string(lineOf(text, "  lr:")), "policy.lr", "expected a number"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, UnknownKeyIsRejectedWithItsLine) {
  const std::string text = insertAfter(config_text_, "  lr:", "  lrr: 0.001");
  const std::string bad = writeConfig("unknown_key.yaml", text);
  const RunResult r = expectTrainFails(
      bad, {bad + ":" + std::to_string(lineOf(text, "  lrr:")), "policy.lrr", "unknown key"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, UnknownTopLevelAndTrainingKeysAreRejected) {
  const std::string top = writeConfig("top.yaml", "sed: 4\n" + config_text_);
  expectTrainFails(top, {top, "sed", "unknown key"});
  const std::string training =
      writeConfig("training.yaml", insertAfter(config_text_, "  learn_step:", "  learn_stp: 3"));
  expectTrainFails(training, {training, "training.learn_stp", "unknown key"});
}

TEST_F(Cli, BadOverrideIsAConfigError) {
  const RunResult r =
      expectTrainFails(config_, {"policy.lr", "expected a number"}, {"--set", "policy.lr=abc"});
  EXPECT_EQ(r.exit_code, 2);
  const RunResult range =
      expectTrainFails(config_, {"environment.width"}, {"--set", "environment.width=1"});
  EXPECT_EQ(range.exit_code, 2);
}

TEST_F(Cli, NonexistentConfigIsNamed) {
  const std::string missing = dir_.file("does_not_exist.yaml");
  expectTrainFails(missing, {missing});
  const RunResult r = runQplan({"eval", missing, "--weights", dir_.file("w.qpw")});
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.err, missing);
}

TEST_F(Cli, MalformedYamlNamesFileAndLine) {
  const std::string bad = writeConfig("broken.yaml", config_text_ + "policy: [unclosed\n");
  expectTrainFails(bad, {bad});
}

TEST_F(Cli, CorruptWeightsAreNamedAndNoDumpIsLeft) {
  const std::string good = readFile(trainedWeights());
  const std::string corrupt = dir_.file("corrupt.qpw");
  std::string bytes = good;
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x40);
  writeFile(corrupt, bytes);
  const std::string truncated = dir_.file("truncated.qpw");
  writeFile(truncated, good.substr(0, good.size() / 3));
  const std::string missing = dir_.file("missing.qpw");
  for (const std::string& weights : {corrupt, truncated, missing}) {
    SCOPED_TRACE(weights);
    const std::string dump = dir_.file("dump.jsonl");
    const RunResult r = runQplan({"eval", config_, "--weights", weights, "--episodes", "5",
                                  "--dump-episodes", dump, "--json"});
    EXPECT_NE(r.exit_code, 0) << describe(r);
    EXPECT_CONTAINS(r.err, weights);
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(dump)) << describe(r);
    EXPECT_FALSE(fs::exists(dump + ".partial")) << describe(r);
  }
}

TEST_F(Cli, WeightsOfAnotherArchitectureAreRejected) {
  const RunResult r = runQplan({"eval", config_, "--weights", trainedWeights(), "--episodes", "5",
                                "--set", "policy.hidden=[7]"});
  EXPECT_EQ(r.exit_code, 4) << describe(r);
  EXPECT_CONTAINS(r.err, trainedWeights());
}

TEST_F(Cli, EvalConfigErrorsAreReportedToo) {
  const std::string text = replaceLine(config_text_, "  lr:", "  lr: \"abc\"");
  const std::string bad = writeConfig("bad_lr.yaml", text);
  const RunResult r = runQplan({"eval", bad, "--weights", trainedWeights(), "--episodes", "5"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, bad + ":" + std::to_string(lineOf(text, "  lr:")));
}

}  // namespace
