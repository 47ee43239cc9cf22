// Readings outside a sensor's declared bounds (docs/reliability.md, "Readings
// outside their bounds"), through the qplan binary: train and eval warn once
// per feature on stderr (name, value, bound, pose) and count every such
// reading in summary.json and eval --json; eval's counts are checked against
// an independent count over its episode dump. The test sensor
// overrange_sensor (tests/fixtures/plugins/overrange_sensor.cpp) reads
// goal_distance above its bound 4 whenever the goal is farther, and
// heading_cos below its bound 0 whenever the robot faces west-ish.
#include <cmath>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;

const std::string kTestPlugins = "QPLAN_PLUGIN_PATH=" + shellQuote(QPLAN_TEST_PLUGIN_DIR);

/// The number of stderr lines that warn about `feature` being clipped.
int warningsAbout(const std::string& err, const std::string& feature) {
  int n = 0;
  for (const auto& line : splitLines(err))
    if (line.find("qplan: warning:") != std::string::npos &&
        line.find("'" + feature + "' read") != std::string::npos)
      ++n;
  return n;
}

/// Counts, from an episode dump, the observations whose overrange_sensor
/// readings leave their bounds: every recorded pose is observed except a
/// colliding action's target. goal_distance = |goal - cell| > 4 (cell
/// centres, resolution 1); heading_cos = cos(heading * 45 deg) < 0, i.e.
/// headings 3, 4 and 5.
std::pair<long, long> clippedInDump(const std::string& path) {
  long distance = 0, heading = 0;
  for (const auto& line : splitLines(readFile(path))) {
    const nlohmann::json e = nlohmann::json::parse(line);
    const auto& poses = e["poses"];
    std::size_t observed = poses.size();
    if (e["outcome"] == "collision") --observed;
    const double gx = e["goal"][0], gy = e["goal"][1];
    for (std::size_t i = 0; i < observed; ++i) {
      const double x = poses[i][0], y = poses[i][1];
      const int h = poses[i][2];
      if (std::hypot(gx - x, gy - y) > 4.0) ++distance;
      if (h >= 3 && h <= 5) ++heading;
    }
  }
  return {distance, heading};
}

class CliClipping : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    overrange_config_ = writeConfig("overrange.yaml", withSensor("overrange_sensor"));
  }
  std::string overrange_config_;
};

TEST_F(CliClipping, TrainWarnsOncePerFeatureAndCountsEveryClippedReading) {
  const std::string out = dir_.file("overrange_run");
  const RunResult r = runQplan({"train", overrange_config_, "--out", out, "--quiet"}, kTestPlugins);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "goal_distance"), 1) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "heading_cos"), 1) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "goal_bearing"), 0) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "obstacle_ahead"), 0) << describe(r);
  EXPECT_CONTAINS(r.err,
                  "environment 'grid_env' with sensor 'overrange_sensor': feature 3 "
                  "'goal_distance' read ");
  EXPECT_CONTAINS(r.err, ", above its declared bound 4, at pose (");
  EXPECT_CONTAINS(r.err, "feature 2 'heading_cos' read -");
  EXPECT_CONTAINS(r.err, ", below its declared bound 0, at pose (");

  const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  const nlohmann::json& all = summary["clipped_readings"];
  const nlohmann::json& test = summary["test"]["clipped_readings"];
  ASSERT_EQ(all.size(), 2u) << summary.dump(2);
  ASSERT_EQ(test.size(), 2u) << summary.dump(2);
  for (const char* feature : {"goal_distance", "heading_cos"}) {
    EXPECT_GT(test[feature].get<long>(), 0) << feature;
    // The run's count covers training and evaluation-curve episodes too.
    EXPECT_GT(all[feature].get<long>(), test[feature].get<long>()) << feature;
  }
}

TEST_F(CliClipping, EvalCountsMatchAnIndependentCountOverItsDump) {
  const std::string out = dir_.file("overrange_trained");
  const RunResult trained =
      runQplan({"train", overrange_config_, "--out", out, "--quiet"}, kTestPlugins);
  ASSERT_EQ(trained.exit_code, 0) << describe(trained);
  const std::string dump = dir_.file("episodes.jsonl");
  const RunResult r =
      runQplan({"eval", overrange_config_, "--weights", out + "/weights.qpw", "--episodes", "40",
                "--seed", "5", "--json", "--dump-episodes", dump},
               kTestPlugins);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "goal_distance"), 1) << describe(r);
  EXPECT_EQ(warningsAbout(r.err, "heading_cos"), 1) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto [distance, heading] = clippedInDump(dump);
  ASSERT_GT(distance, 0);
  ASSERT_GT(heading, 0);
  EXPECT_EQ(j["clipped_readings"]["goal_distance"].get<long>(), distance) << r.out;
  EXPECT_EQ(j["clipped_readings"]["heading_cos"].get<long>(), heading) << r.out;
  EXPECT_EQ(j["clipped_readings"].size(), 2u) << r.out;
}

TEST_F(CliClipping, CountsAreDeterministic) {
  // Two runs of one config: the counts, like every number of the run, agree.
  const std::string a = dir_.file("a"), b = dir_.file("b");
  for (const auto& out : {a, b}) {
    const RunResult r =
        runQplan({"train", overrange_config_, "--out", out, "--quiet"}, kTestPlugins);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  nlohmann::json sa = nlohmann::json::parse(readFile(a + "/summary.json"));
  nlohmann::json sb = nlohmann::json::parse(readFile(b + "/summary.json"));
  for (auto* s : {&sa, &sb}) {
    s->erase("train_wall_seconds");
    s->erase("weights");
    (*s)["test"].erase("wall_seconds");
  }
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(readFile(a + "/weights.qpw"), readFile(b + "/weights.qpw"));
}

TEST_F(Cli, InBoundsReadingsNeitherWarnNorCount) {
  // sector3 on 21x21 maps: every reading is within its bounds.
  const std::string out = dir_.file("in_bounds");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NOT_CONTAINS(r.err, "declared bound");
  const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary["clipped_readings"], nlohmann::json::object());
  EXPECT_EQ(summary["test"]["clipped_readings"], nlohmann::json::object());
  // The same sensor with a goal_distance bound of 5 cells clips, and says so.
  const RunResult narrow =
      runQplan({"eval", config_, "--weights", out + "/weights.qpw", "--episodes", "10", "--seed",
                "2", "--json", "--set", "environment.sensor.goal_distance_max=5"});
  ASSERT_EQ(narrow.exit_code, 0) << describe(narrow);
  EXPECT_EQ(warningsAbout(narrow.err, "goal_distance"), 1) << describe(narrow);
  const nlohmann::json j = nlohmann::json::parse(narrow.out);
  EXPECT_GT(j["clipped_readings"]["goal_distance"].get<long>(), 0) << narrow.out;
}

}  // namespace
