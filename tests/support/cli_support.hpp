#pragma once
// Shared by the `qplan` command tests (test_cli.cpp, test_cli_plugins.cpp):
// run the real binary, capture its output, and edit the tiny training config.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace qplan_cli_test {

namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::TempDir;
using qplan_test::writeFile;

inline const std::string kQplan = QPLAN_BINARY;
inline const std::string kPaperConfig = std::string(QPLAN_SOURCE_DIR) + "/configs/paper/empty.yaml";

inline std::string shellQuote(const std::string& s) {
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
inline RunResult runQplan(const std::vector<std::string>& args, const std::string& env = "") {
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

inline std::string describe(const RunResult& r) {
  return "command: " + r.command + "\nexit code: " + std::to_string(r.exit_code) +
         "\n--- stdout ---\n" + r.out + "--- stderr ---\n" + r.err;
}

inline std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// The first line of `text` that starts with `prefix`, or "".
inline std::string lineStartingWith(const std::string& text, const std::string& prefix) {
  for (const auto& line : splitLines(text))
    if (line.rfind(prefix, 0) == 0) return line;
  return "";
}

/// The environment assignment that puts the test plugins on the search path.
inline const std::string kTestPluginPath = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);

inline std::string joinLines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// A training config with its policy section replaced by the straight_ahead
/// test policy (no parameters) and no replay section.
inline std::string straightAheadConfig(const std::string& config) {
  std::string out;
  bool skipping = false;
  for (const auto& line : splitLines(config)) {
    if (line.rfind("policy:", 0) == 0) {
      out += "policy:\n  plugin: straight_ahead\n";
      skipping = true;
      continue;
    }
    if (line.rfind("replay:", 0) == 0) {
      skipping = true;
      continue;
    }
    if (skipping && !line.empty() && line[0] != ' ' && line[0] != '#') skipping = false;
    if (!skipping) out += line + "\n";
  }
  return out;
}

/// Replaces the one line starting with `prefix` by `replacement` (or removes
/// it when `replacement` is empty); fails the test unless exactly one matches.
inline std::string replaceLine(const std::string& yaml, const std::string& prefix,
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
inline std::string insertAfter(const std::string& yaml, const std::string& after,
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
inline int lineOf(const std::string& yaml, const std::string& prefix) {
  const auto lines = splitLines(yaml);
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return static_cast<int>(i) + 1;
  ADD_FAILURE() << "no line starting with " << prefix;
  return -1;
}

/// The paper config with a budget that trains in well under a second.
inline std::string tinyConfigText() {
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

inline bool noPartialFilesIn(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".partial") != std::string::npos)
      return false;
  }
  return true;
}

inline std::vector<std::vector<std::string>> readCsv(const std::string& text) {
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
inline std::string withoutWallSeconds(const std::string& csv) {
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

}  // namespace qplan_cli_test
