// `qplan train` and `qplan eval --json` end to end on point_world, a world
// without a grid: the real binary and plugins, a fixed seed, and the success
// and path metrics the runtime gets from Environment::episodeMetrics().
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::TempDir;

const std::string kConfig = QPLAN_POINT_WORLD_CONFIG;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

RunResult runQplan(const TempDir& dir, const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string out = dir.file("out" + std::to_string(counter) + ".txt");
  const std::string err = dir.file("err" + std::to_string(counter++) + ".txt");
  std::string command = "'" QPLAN_BINARY "'";
  for (const auto& a : args) command += " '" + a + "'";  // no quotes in our arguments
  const int status = std::system((command + " >'" + out + "' 2>'" + err + "' </dev/null").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, readFile(out), readFile(err)};
}

/// Rates add up, the interval holds the rate, path metrics are finite and
/// no better than the lower-bound optimum.
void expectConsistent(const nlohmann::json& j, long episodes) {
  ASSERT_TRUE(j.is_object()) << j.dump();
  EXPECT_EQ(j.at("episodes"), episodes);
  const double rate = j.at("success_rate");
  const double total = rate + j.at("collision_rate").get<double>() +
                       j.at("truncation_rate").get<double>() + j.at("deadlock_rate").get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12) << j.dump();
  EXPECT_LE(j.at("success_ci95")[0].get<double>(), rate);
  EXPECT_GE(j.at("success_ci95")[1].get<double>(), rate);
  for (const char* key : {"path_length_mean", "path_steps_mean", "path_ratio_mean",
                          "path_ratio_max", "path_steps_ratio_mean"}) {
    const double v = j.at(key);
    EXPECT_TRUE(std::isfinite(v)) << key;
    EXPECT_GT(v, 0.0) << key << " (successes need a path)";
  }
  EXPECT_GE(j.at("path_ratio_mean").get<double>(), 1.0 - 1e-12)
      << "optimal_length is a lower bound";
  EXPECT_GE(j.at("path_steps_ratio_mean").get<double>(), 1.0 - 1e-12);
  EXPECT_GE(j.at("path_ratio_max").get<double>(), j.at("path_ratio_mean").get<double>());
  EXPECT_DOUBLE_EQ(j.at("path_length_mean").get<double>(), j.at("path_steps_mean").get<double>())
      << "every move is one step of length 1";
}

class PointWorldCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("QPLAN_PLUGIN_PATH");  // only the build tree's plugins
    dir_ = new TempDir("qplan_point_world_cli");
    train_ =
        new RunResult(runQplan(*dir_, {"train", kConfig, "--out", dir_->file("run"), "--quiet"}));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete dir_;
  }
  static std::string weights() { return dir_->file("run/weights.qpw"); }
  static nlohmann::json evalJson(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"eval", kConfig,  "--weights", weights(), "--episodes",
                                  "100",  "--seed", "3",         "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runQplan(*dir_, args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  static TempDir* dir_;
  static RunResult* train_;
};
TempDir* PointWorldCli::dir_ = nullptr;
RunResult* PointWorldCli::train_ = nullptr;

TEST_F(PointWorldCli, TrainLearnsToReachTheGoal) {
  ASSERT_EQ(train_->exit_code, 0) << train_->err;
  const auto summary = nlohmann::json::parse(readFile(dir_->file("run/summary.json")));
  EXPECT_EQ(summary.at("seed"), 1);
  const nlohmann::json& test = summary.at("test");
  expectConsistent(test, 200);
  // Seed 1 reaches 96.5% (an untrained policy: 0%); a margin for FP differences.
  EXPECT_GE(test.at("success_rate").get<double>(), 0.85) << test.dump();
  EXPECT_LE(test.at("path_ratio_mean").get<double>(), 1.6) << test.dump();
}

TEST_F(PointWorldCli, EvalJsonReportsSuccessAndPathMetrics) {
  ASSERT_EQ(train_->exit_code, 0) << train_->err;
  nlohmann::json a = evalJson();
  expectConsistent(a, 100);
  EXPECT_GE(a.at("success_rate").get<double>(), 0.85) << a.dump();
  nlohmann::json b = evalJson();
  a.erase("wall_seconds");
  b.erase("wall_seconds");
  EXPECT_EQ(a.dump(), b.dump()) << "a fixed seed gives the same evaluation";
}

TEST_F(PointWorldCli, DumpsHoldWhatCoreKnowsWithoutGridFields) {
  ASSERT_EQ(train_->exit_code, 0) << train_->err;
  const std::string dump = dir_->file("episodes.jsonl");
  const nlohmann::json report = evalJson({"--dump-episodes", dump});
  std::istringstream in(readFile(dump));
  std::string line;
  int lines = 0, successes = 0;
  while (std::getline(in, line)) {
    const auto e = nlohmann::json::parse(line);
    ++lines;
    for (const char* key : {"seed", "outcome", "path_length", "optimal_length"})
      EXPECT_TRUE(e.contains(key)) << key << " missing: " << line;
    EXPECT_FALSE(e.contains("map") || e.contains("poses")) << "not a grid episode: " << line;
    if (e.at("outcome") == "success") {
      ++successes;
      EXPECT_GE(e.at("path_length").get<double>(), e.at("optimal_length").get<double>());
    }
  }
  EXPECT_EQ(lines, 100);
  EXPECT_DOUBLE_EQ(report.at("success_rate").get<double>(), successes / 100.0);
}

}  // namespace
