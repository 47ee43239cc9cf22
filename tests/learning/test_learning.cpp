// Learning tests: with fixed seeds and reduced budgets, greedy Double BP Q
// must actually learn. Test tasks come from the Test seed stream, disjoint
// from the training and evaluation-curve streams.
#include <gtest/gtest.h>

#include <unistd.h>

#include <zlib.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/runtime/curriculum.hpp"
#include "qplan/runtime/training.hpp"

namespace qplan {
namespace {

// Per process, so that two test runs (two build trees) never share a folder.
std::filesystem::path scratchDir(const std::string& tag) {
  return std::filesystem::temp_directory_path() /
         ("qplan-learning-" + tag + "-" + std::to_string(getpid()));
}

runtime::TrainingResult trainReduced(const std::string& config, long episodes,
                                     const std::string& tag,
                                     const std::vector<std::string>& overrides = {}) {
  Params params = loadConfigFile(std::string(QPLAN_SOURCE_DIR) + "/configs/" + config);
  for (const auto& o : overrides) params.applyOverride(o);
  params.applyOverride("training.episodes=" + std::to_string(episodes));
  params.applyOverride("training.eval_episodes=50");
  params.applyOverride("training.test_episodes=200");
  params.applyOverride("training.test_seed=7");
  const auto out = scratchDir(tag);
  std::filesystem::remove_all(out);
  auto result = runtime::train(params, out.string(), {});
  std::filesystem::remove_all(out);
  return result;
}

TEST(Learning, QplanEmptyReachesNinetyPercentOnTwoHundredTestMaps) {
  const auto result = trainReduced("qplan/empty.yaml", 500, "qplan");
  EXPECT_EQ(result.test.episodes, 200);
  EXPECT_GE(result.test.success_rate, 0.90);
  EXPECT_LE(result.test.path_ratio_mean, 1.10);
}

TEST(Learning, PaperEmptyLearnsFarBeyondChance) {
  // The paper-faithful state and network learn more slowly and plateau lower
  // (docs/results/empty.md); a policy that learned nothing scores ~0 here.
  const auto result = trainReduced("paper/empty.yaml", 600, "paper");
  EXPECT_GE(result.test.success_rate, 0.50);
}

TEST(Learning, PaperEmptyLearnsInFloat32) {
  // policy.precision=float32 (plugins/double_bp_q): the same budget, test maps
  // and threshold as PaperEmptyLearnsFarBeyondChance.
  const auto result =
      trainReduced("paper/empty.yaml", 600, "paper-float32", {"policy.precision=float32"});
  EXPECT_EQ(result.test.episodes, 200);
  EXPECT_GE(result.test.success_rate, 0.50);
}

TEST(Learning, TabularDoubleQLearnsTheEmptyStage) {
  // The paper's baseline on the paper's empty stage, as the curriculum runs it.
  Params params = loadConfigFile(std::string(QPLAN_SOURCE_DIR) + "/configs/paper/empty.yaml");
  Params policy = parseConfig(
      "plugin: double_q_tabular\nlr: 0.1\ngamma: 0.95\nbins: [4, 4, 4, 8, 8]\n", "test");
  policy.setChild("epsilon", params.child("policy").child("epsilon").clone());
  params.setChild("policy", policy);
  params.erase("replay");
  params.applyOverride("training.eval_episodes=50");
  params.applyOverride("training.test_episodes=200");
  params.applyOverride("training.test_seed=7");
  const auto out = scratchDir("tabular");
  std::filesystem::remove_all(out);
  const auto result = runtime::train(params, out.string(), {});
  std::filesystem::remove_all(out);
  // Measured 67.5%; an untrained table (all ties -> always a1) circles and scores ~0.
  EXPECT_GE(result.test.success_rate, 0.50);
}

TEST(Learning, CurriculumTransfersTabularDoubleQToSparseMaps) {
  // empty -> sparse through `qplan curriculum`, with the paper's budgets.
  const auto out = scratchDir("curriculum");
  std::filesystem::remove_all(out);
  runtime::CurriculumOptions options;
  options.algorithms = {"double_q_tabular"};
  options.stages = {"sparse"};
  options.overrides = {"training.eval_episodes=50", "training.test_episodes=200"};
  const auto runs = runtime::runCurriculum(
      std::string(QPLAN_SOURCE_DIR) + "/configs/paper/curriculum.yaml", out.string(), options, {});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].stage, "sparse");
  EXPECT_TRUE(std::filesystem::exists(out / "double_q_tabular/sparse/test_episodes.jsonl.gz"));
  EXPECT_TRUE(std::filesystem::exists(out / "curriculum.json"));
  EXPECT_GE(runs[1].result.test.success_rate, 0.35);
  std::filesystem::remove_all(out);
}

TEST(Learning, ValueLookaheadCrossesAFewHumans) {
  // CrowdNav's 5-human circle crossing with value_lookahead's configuration
  // of record (docs/crowd.md, "Learned policies": 0.967 after 5000
  // episodes), on 300 episodes; its first tuning try reached 0.825 on that
  // budget, and every classical baseline stays below 0.78 here.
  const auto result = trainReduced("crowd/circle5-value_lookahead.yaml", 300, "value-lookahead");
  EXPECT_EQ(result.test.episodes, 200);
  EXPECT_GE(result.test.success_rate, 0.60);
}

TEST(Learning, TurningInPlaceIsTrainedOnRoomMaps) {
  // configs/qplan/curriculum_rooms.yaml's first two stages (obstacle-free,
  // then rooms with doors; actions: paper3_plus_spin, corner_cutting: forbid)
  // on 21x21 maps with reduced budgets. The greedy test episodes must succeed
  // on rooms and turn in place along the way: spins are learned actions.
  const auto out = scratchDir("rooms");
  std::filesystem::remove_all(out);
  runtime::CurriculumOptions options;
  options.stages = {"rooms"};
  options.overrides = {"environment.width=21",       "environment.height=21",
                       "training.episodes=300",      "training.eval_episodes=50",
                       "training.test_episodes=200", "training.test_seed=7"};
  const auto runs =
      runtime::runCurriculum(std::string(QPLAN_SOURCE_DIR) + "/configs/qplan/curriculum_rooms.yaml",
                             out.string(), options, {});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].stage, "rooms");
  EXPECT_EQ(runs[1].result.test.episodes, 200);
  // Measured 49.0%; trained from scratch on rooms the same budget scores ~0.
  EXPECT_GE(runs[1].result.test.success_rate, 0.35);
  // The dump records the action set, and the greedy policy turns in place.
  long spins = 0, successes_with_spins = 0;
  gzFile dump = gzopen((out / "double_bp_q/rooms/test_episodes.jsonl.gz").c_str(), "rb");
  ASSERT_NE(dump, nullptr);
  std::string line;
  char buffer[65536];
  while (gzgets(dump, buffer, sizeof buffer) != nullptr) {
    line += buffer;
    if (line.back() != '\n') continue;
    const auto episode = nlohmann::json::parse(line);
    line.clear();
    EXPECT_EQ(episode.at("action_set"), "paper3_plus_spin");
    long here = 0;
    for (int a : episode.at("actions").get<std::vector<int>>()) here += a >= 3 ? 1 : 0;
    spins += here;
    successes_with_spins += (here > 0 && episode.at("outcome") == "success") ? 1 : 0;
  }
  gzclose(dump);
  EXPECT_GT(spins, 0);
  EXPECT_GT(successes_with_spins, 0);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace qplan
