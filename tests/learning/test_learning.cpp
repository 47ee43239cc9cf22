// Learning tests: with fixed seeds and reduced budgets, greedy Double BP Q
// must actually learn. Test tasks come from the Test seed stream, disjoint
// from the training and evaluation-curve streams.
#include <gtest/gtest.h>

#include <filesystem>

#include "qplan/config.hpp"
#include "training.hpp"

namespace qplan {
namespace {

app::TrainingResult trainReduced(const std::string& config, long episodes, const std::string& tag) {
  Params params = loadConfigFile(std::string(QPLAN_SOURCE_DIR) + "/configs/" + config);
  params.applyOverride("training.episodes=" + std::to_string(episodes));
  params.applyOverride("training.eval_episodes=50");
  params.applyOverride("training.test_episodes=200");
  params.applyOverride("training.test_seed=7");
  const auto out = std::filesystem::temp_directory_path() / ("qplan-learning-" + tag);
  std::filesystem::remove_all(out);
  auto result = app::train(params, out.string(), {});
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

}  // namespace
}  // namespace qplan
