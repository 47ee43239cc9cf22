// qplan::runtime::train on point_world (plugins/point_world/point_world.yaml:
// sector3, Double BP Q, uniform replay; seed 1): the run learns, far beyond
// the policy it starts from, and the same config gives the same run bit for
// bit, while another seed gives another. A fixed seed, so the thresholds are
// checked against one known run, with margin.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "point_world_runs.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/evaluation.hpp"
#include "qplan/runtime/training.hpp"
#include "test_util.hpp"

namespace qplan {
namespace {

namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::runOutputs;

struct TrainedRun {
  runtime::TrainingResult result;
  fs::path out;
};

TrainedRun trainPointWorld(const fs::path& out, const std::vector<std::string>& overrides = {}) {
  runtime::TrainingOptions options;
  options.test_dump_path = (out / "test_episodes.jsonl").string();
  TrainedRun run{runtime::train(qplan_test::pointWorldConfig(overrides), out.string(), {}, options),
                 out};
  return run;
}

class TrainingOnPointWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new qplan_test::TempDir("qplan_train_point_world");
    first_ = new TrainedRun(trainPointWorld(dir_->path() / "first"));
  }
  static void TearDownTestSuite() {
    delete first_;
    delete dir_;
  }
  static qplan_test::TempDir* dir_;
  static TrainedRun* first_;
};
qplan_test::TempDir* TrainingOnPointWorld::dir_ = nullptr;
TrainedRun* TrainingOnPointWorld::first_ = nullptr;

TEST_F(TrainingOnPointWorld, LearnsToReachTheGoalFarBeyondTheUntrainedPolicy) {
  const runtime::EvalReport& test = first_->result.test;
  EXPECT_EQ(test.episodes, 200);
  EXPECT_GE(test.success_rate, 0.85) << "measured 0.965 (seed 1)";
  EXPECT_FALSE(first_->result.rounds.empty());

  // The config's policy before any learning, on the same 200 test tasks.
  const PluginLoader loader({QPLAN_BUILD_PLUGIN_DIR});
  Params config = qplan_test::pointWorldConfig();
  auto env = runtime::makeEnvironment(loader, config.child("environment"));
  auto policy = runtime::makePolicy(loader, config.child("policy"), *env, 1);
  const runtime::EvalReport untrained =
      runtime::evaluate(*env, *policy, runtime::TaskStream::Test, 0, 200);
  EXPECT_EQ(untrained.episodes, 200);
  EXPECT_LE(untrained.success_rate, 0.30) << "measured 0.015";
  EXPECT_GE(test.success_rate, untrained.success_rate + 0.5);
}

TEST_F(TrainingOnPointWorld, TheSameConfigGivesTheSameRunBitForBitAndAnotherSeedAnother) {
  const TrainedRun again = trainPointWorld(dir_->path() / "again");
  EXPECT_EQ(runOutputs(again.out), runOutputs(first_->out));
  EXPECT_EQ(readFile((again.out / "test_episodes.jsonl").string()),
            readFile((first_->out / "test_episodes.jsonl").string()));
  ASSERT_EQ(again.result.rounds.size(), first_->result.rounds.size());
  for (std::size_t i = 0; i < again.result.rounds.size(); ++i) {
    EXPECT_EQ(again.result.rounds[i].eval_success, first_->result.rounds[i].eval_success) << i;
    EXPECT_EQ(again.result.rounds[i].mean_loss, first_->result.rounds[i].mean_loss) << i;
    EXPECT_EQ(again.result.rounds[i].progress, first_->result.rounds[i].progress) << i;
  }
  EXPECT_EQ(again.result.test.success_rate, first_->result.test.success_rate);
  EXPECT_EQ(again.result.test.path_length_mean, first_->result.test.path_length_mean);

  const TrainedRun other = trainPointWorld(dir_->path() / "seed2", {"seed=2"});
  EXPECT_NE(readFile((other.out / "weights.qpw").string()),
            readFile((first_->out / "weights.qpw").string()));
}

}  // namespace
}  // namespace qplan
