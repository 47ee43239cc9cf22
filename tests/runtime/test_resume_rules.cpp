// What a resumed run accepts and refuses (docs/reliability.md, "Run folders
// and exact resume"), through qplan::runtime::train and run_folder.hpp
// directly: a run interrupted after a checkpoint continues from it, one
// interrupted before its first checkpoint starts again, an empty or missing
// folder starts the run, and each gives the outputs of an uninterrupted run;
// a complete run, another config, kind or plugins, a folder without a
// manifest and a damaged checkpoint are refused. Runs are tiny point_world
// trainings; an interruption is an exception thrown from the progress
// callback at the end of a round (the CLI's SIGKILL tests: resume.*).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "point_world_runs.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/training.hpp"
#include "test_util.hpp"

namespace qplan {
namespace {

namespace fs = std::filesystem;
using qplan::test::configError;
using qplan_test::readFile;
using qplan_test::RunOutputs;
using qplan_test::runOutputs;
using qplan_test::snapshot;
using qplan_test::writeFile;
using runtime::FolderMode;

/// A tiny run of about 30 rounds that checkpoints after every round.
Params tinyConfig(const std::vector<std::string>& more = {}) {
  std::vector<std::string> overrides{"training.episodes=150",        "training.start_step=100",
                                     "training.learn_step=40",       "training.eval_episodes=5",
                                     "training.test_episodes=20",    "training.checkpoint_every=1",
                                     "training.checkpoint_seconds=0"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return qplan_test::pointWorldConfig(overrides);
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted by the test") {}
};

/// Counts the progress callback's calls (one per round, one before the
/// test) and throws Interrupted at call `stop_at` (0: never).
struct Progress {
  long stop_at = 0;
  long calls = 0;
  runtime::ProgressFn fn() {
    return [this](double, const std::string&) {
      if (++calls == stop_at) throw Interrupted();
    };
  }
};

runtime::TrainingResult train(const fs::path& out, FolderMode mode, Progress* progress = nullptr,
                              Params config = tinyConfig()) {
  runtime::TrainingOptions options;
  options.folder = mode;
  return runtime::train(config, out.string(), progress ? progress->fn() : runtime::ProgressFn{},
                        options);
}

nlohmann::json jsonOf(const fs::path& file) {
  return nlohmann::json::parse(readFile(file.string()));
}

class ResumeRules : public ::testing::Test {
 protected:
  /// One uninterrupted run of tinyConfig(), the outputs every rule below must give.
  static void SetUpTestSuite() {
    reference_dir_ = new qplan_test::TempDir("qplan_resume_reference");
    const fs::path out = reference_dir_->path() / "run";
    Progress counted;
    const auto result = train(out, FolderMode::Fresh, &counted);
    reference_ = new RunOutputs(runOutputs(out));
    reference_rounds_ = static_cast<long>(result.rounds.size());
    ASSERT_EQ(counted.calls, reference_rounds_ + 1);
    ASSERT_GE(reference_rounds_, 10) << "too few rounds to interrupt in between";
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete reference_dir_;
  }
  static const RunOutputs& reference() { return *reference_; }
  fs::path path(const std::string& name) const { return dir_.path() / name; }

  /// A run in `name` interrupted at the end of round `round`; its folder.
  fs::path interruptedRun(const std::string& name, long round) {
    const fs::path out = path(name);
    Progress stop{round};
    EXPECT_THROW(train(out, FolderMode::Fresh, &stop), Interrupted);
    return out;
  }

  static qplan_test::TempDir* reference_dir_;
  static RunOutputs* reference_;
  static long reference_rounds_;
  const qplan_test::TempDir dir_{"qplan_resume_rules"};
};
qplan_test::TempDir* ResumeRules::reference_dir_ = nullptr;
RunOutputs* ResumeRules::reference_ = nullptr;
long ResumeRules::reference_rounds_ = 0;

// ---- what a resume accepts ------------------------------------------------------

TEST_F(ResumeRules, AnInterruptedRunContinuesFromItsLastCheckpointToTheUninterruptedOutputs) {
  const fs::path out = interruptedRun("run", 4);
  // The run says it failed, and why, and keeps its last checkpoint.
  const nlohmann::json manifest = jsonOf(out / "run.json");
  EXPECT_EQ(manifest["state"], "failed");
  EXPECT_EQ(manifest["exit_code"], 1);
  EXPECT_EQ(manifest["error"], "interrupted by the test");
  ASSERT_TRUE(fs::exists(out / "checkpoint.json"));
  const long first = jsonOf(out / "checkpoint.json")["round"].get<long>();
  EXPECT_GE(first, 1);
  EXPECT_LT(first, 4);

  // Resumed and interrupted again, then killed as SIGKILL leaves a run
  // (state running), then resumed to the end.
  Progress again{3};
  EXPECT_THROW(train(out, FolderMode::Resume, &again), Interrupted);
  const long second = jsonOf(out / "checkpoint.json")["round"].get<long>();
  EXPECT_GT(second, first);
  nlohmann::json killed = jsonOf(out / "run.json");
  killed["state"] = "running";
  writeFile((out / "run.json").string(), killed.dump(2));
  Progress last;
  const auto result = train(out, FolderMode::Resume, &last);

  // It ran the rounds after the checkpoint only, and gave the same outputs.
  EXPECT_EQ(last.calls, reference_rounds_ - second + 1);
  EXPECT_EQ(static_cast<long>(result.rounds.size()), reference_rounds_);
  EXPECT_EQ(runOutputs(out), reference());
  EXPECT_EQ(jsonOf(out / "run.json")["state"], "complete");
  EXPECT_FALSE(jsonOf(out / "run.json").contains("error"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.json"));
  EXPECT_FALSE(fs::exists(out / "checkpoints"));
  EXPECT_FALSE(fs::exists(out / "best.qpw.partial"));
}

TEST_F(ResumeRules, ARunInterruptedBeforeItsFirstCheckpointStartsAgainFromTheBeginning) {
  const fs::path out = interruptedRun("run", 1);  // the first checkpoint follows round 1
  ASSERT_TRUE(fs::exists(out / "run.json"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.json"));
  Progress counted;
  train(out, FolderMode::Resume, &counted);
  EXPECT_EQ(counted.calls, reference_rounds_ + 1);  // every round again
  EXPECT_EQ(runOutputs(out), reference());
}

TEST_F(ResumeRules, AMissingOrEmptyFolderOrOnlyAPartialManifestStartsTheRun) {
  train(path("missing"), FolderMode::Resume);
  EXPECT_EQ(runOutputs(path("missing")), reference());
  fs::create_directories(path("empty"));
  train(path("empty"), FolderMode::Resume);
  EXPECT_EQ(runOutputs(path("empty")), reference());
  // A kill while the first manifest was being written leaves only this.
  fs::create_directories(path("partial"));
  writeFile((path("partial") / "run.json.partial").string(), "{\"kind\": \"tr");
  train(path("partial"), FolderMode::Fresh);
  EXPECT_EQ(runOutputs(path("partial")), reference());
}

TEST_F(ResumeRules, OverwriteReplacesOnlyQplansOutputsOfARun) {
  const fs::path out = interruptedRun("run", 5);
  writeFile((out / "notes.txt").string(), "mine\n");
  train(out, FolderMode::Overwrite);
  EXPECT_EQ(runOutputs(out), reference());
  EXPECT_EQ(readFile((out / "notes.txt").string()), "mine\n");
  EXPECT_FALSE(fs::exists(out / "checkpoint.json"));
}

// ---- what a resume refuses, changing nothing ------------------------------------

TEST_F(ResumeRules, ACompleteRunIsNotResumed) {
  const fs::path out = path("run");
  train(out, FolderMode::Fresh);
  const auto before = snapshot(out);
  const std::string e = configError([&] { train(out, FolderMode::Resume); });
  EXPECT_CONTAINS(e, "--resume " + out.string());
  EXPECT_CONTAINS(e, "already complete");
  EXPECT_EQ(snapshot(out), before);
}

TEST_F(ResumeRules, AnotherConfigKindOrPluginsIsNotTheRunAndIsRefused) {
  const fs::path out = interruptedRun("run", 5);
  const fs::path manifest = out / "run.json";
  const auto before = snapshot(out);
  // The config as used differs (after base: and --set): its hash does.
  std::string e = configError(
      [&] { train(out, FolderMode::Resume, nullptr, tinyConfig({"training.test_episodes=21"})); });
  EXPECT_CONTAINS(e, "--resume " + out.string() + ": run.json records config_hash");
  EXPECT_CONTAINS(e, "differs from the run's");
  EXPECT_EQ(snapshot(out), before);
  // A curriculum's folder is not a training run's.
  const std::string recorded_text = readFile(manifest.string());
  const nlohmann::json recorded = nlohmann::json::parse(recorded_text);
  nlohmann::json edited = recorded;
  edited["kind"] = "curriculum";
  writeFile(manifest.string(), edited.dump(2));
  e = configError([&] { train(out, FolderMode::Resume); });
  EXPECT_CONTAINS(e, "run.json records kind \"curriculum\", this command has \"train\"");
  // Another plugin file or version is another run.
  edited = recorded;
  ASSERT_TRUE(edited["plugins"].is_array() && !edited["plugins"].empty());
  edited["plugins"][0]["version"] = "0.0.0-other";
  writeFile(manifest.string(), edited.dump(2));
  e = configError([&] { train(out, FolderMode::Resume); });
  EXPECT_CONTAINS(e, "run.json records plugins");
  EXPECT_CONTAINS(e, "resume with the same config and plugins, or use --overwrite");
  // Put back, the run resumes.
  writeFile(manifest.string(), recorded_text);
  EXPECT_EQ(snapshot(out), before);
  train(out, FolderMode::Resume);
  EXPECT_EQ(runOutputs(out), reference());
}

TEST_F(ResumeRules, AFolderWithoutAManifestIsNeitherResumedNorOverwrittenNorUsed) {
  const fs::path out = path("mine");
  fs::create_directories(out / "data");
  writeFile((out / "weights.qpw").string(), "not qplan's\n");
  writeFile((out / "data" / "x.csv").string(), "1,2\n");
  const auto before = snapshot(out);
  EXPECT_CONTAINS(configError([&] { train(out, FolderMode::Resume); }),
                  "--resume: the folder holds data, weights.qpw but no qplan run manifest");
  EXPECT_CONTAINS(configError([&] { train(out, FolderMode::Overwrite); }),
                  "--overwrite refused: the folder holds data, weights.qpw");
  EXPECT_CONTAINS(configError([&] { train(out, FolderMode::Fresh); }),
                  "the folder is not empty (it holds data, weights.qpw)");
  EXPECT_EQ(snapshot(out), before);
  // Nor is a file where the folder should be.
  writeFile(path("file").string(), "x");
  EXPECT_CONTAINS(configError([&] { train(path("file"), FolderMode::Resume); }),
                  "exists and is not a folder");
}

TEST_F(ResumeRules, ABadConfigIsRefusedBeforeTheFolderExists) {
  const fs::path out = path("run");
  const std::string e = configError(
      [&] { train(out, FolderMode::Resume, nullptr, tinyConfig({"training.no_such_key=1"})); });
  EXPECT_CONTAINS(e, "no_such_key");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ResumeRules, ADamagedCheckpointIsAFileErrorAndIsKeptNotSilentlyRestarted) {
  const fs::path out = interruptedRun("run", 5);
  const fs::path index = out / "checkpoint.json";
  nlohmann::json damaged = jsonOf(index);
  damaged["format"] = 1;
  writeFile(index.string(), damaged.dump());
  const auto checkpoints = snapshot(out / "checkpoints");
  try {
    train(out, FolderMode::Resume);
    ADD_FAILURE() << "a damaged checkpoint was resumed";
  } catch (const FileFormatError& e) {
    EXPECT_CONTAINS(std::string(e.what()),
                    index.string() + ": checkpoint format 1, this qplan reads 2");
  }
  // The run failed with the file error's exit code; nothing was trained over
  // the checkpoint, which is still there to be repaired.
  const nlohmann::json manifest = jsonOf(out / "run.json");
  EXPECT_EQ(manifest["state"], "failed");
  EXPECT_EQ(manifest["exit_code"], runtime::exitCodeOf(FileFormatError("")));
  EXPECT_EQ(jsonOf(index), damaged);
  EXPECT_EQ(snapshot(out / "checkpoints"), checkpoints);
  EXPECT_FALSE(fs::exists(out / "weights.qpw"));
}

// ---- run_folder.hpp, the rules every command's folder follows -------------------

TEST(RunFolder, RequireSameRunComparesKindConfigHashAndPluginsOnly) {
  const nlohmann::json run = {
      {"kind", "train"},
      {"config_hash", "00000000000000ab"},
      {"plugins",
       nlohmann::json::array({nlohmann::json{{"name", "point_world"}, {"version", "1"}}})},
      {"state", "running"},
      {"command", "qplan train a.yaml"}};
  nlohmann::json same = run;
  same["command"] = "qplan train ./a.yaml --resume";  // not part of what a run is
  same["state"] = "failed";
  EXPECT_NO_THROW(runtime::requireSameRun("d", run, same));
  for (const char* key : {"kind", "config_hash", "plugins"}) {
    nlohmann::json other = run;
    other[key] = "else";
    const std::string e = configError([&] { runtime::requireSameRun("d", run, other); });
    EXPECT_CONTAINS(e, std::string("--resume d: run.json records ") + key);
    EXPECT_CONTAINS(e, "this command has \"else\"");
    nlohmann::json missing = run;
    missing.erase(key);
    EXPECT_CONTAINS(configError([&] { runtime::requireSameRun("d", missing, run); }),
                    std::string("records ") + key + " null");
  }
}

TEST(RunFolder, TheManifestSaysRunningCompleteOrFailedWithTheExitCode) {
  const qplan_test::TempDir dir("qplan_run_manifest");
  const std::string d = dir.path().string();
  EXPECT_TRUE(runtime::readManifest(d).is_null());
  {
    runtime::RunManifest m(d, {{"kind", "train"}, {"config_hash", "ab"}});
    m.running();
    nlohmann::json j = runtime::readManifest(d);
    EXPECT_EQ(j["state"], "running");
    EXPECT_EQ(j["kind"], "train");
    EXPECT_TRUE(j.contains("qplan_version"));
    EXPECT_TRUE(j.contains("plugin_abi"));
    EXPECT_TRUE(j["build"].contains("compiler"));
    m.failed(NonFiniteError("the run diverged"));
    j = runtime::readManifest(d);
    EXPECT_EQ(j["state"], "failed");
    EXPECT_EQ(j["error"], "the run diverged");
    EXPECT_EQ(j["exit_code"], 6);
    m.running();  // resumed: the old error goes
    j = runtime::readManifest(d);
    EXPECT_FALSE(j.contains("error"));
    EXPECT_FALSE(j.contains("exit_code"));
    m.complete();
    EXPECT_EQ(runtime::readManifest(d)["state"], "complete");
  }
  writeFile(dir.file("run.json"), "{\"kind\": \"train\"}");
  EXPECT_THROW(runtime::readManifest(d), FileFormatError);  // no state
  writeFile(dir.file("run.json"), "{not json");
  EXPECT_THROW(runtime::readManifest(d), FileFormatError);
}

TEST(RunFolder, RemoveOutputsRemovesLinksNotWhatTheyPointTo) {
  const qplan_test::TempDir dir("qplan_remove_outputs");
  const fs::path run = dir.path() / "run";
  const fs::path outside = dir.path() / "outside";
  fs::create_directories(run / "checkpoints" / "round-000001");
  fs::create_directories(outside);
  writeFile((outside / "precious.txt").string(), "precious\n");
  writeFile((run / "weights.qpw").string(), "w");
  writeFile((run / "metrics.csv.partial").string(), "m");
  fs::create_symlink(outside, run / "checkpoints" / "round-000001" / "link");
  fs::create_symlink(outside / "precious.txt", run / "summary.json");
  writeFile((run / "notes.txt").string(), "mine");
  runtime::removeOutputs(run.string(),
                         {"weights.qpw", "metrics.csv", "summary.json", "checkpoints"});
  EXPECT_EQ(snapshot(run), (std::map<std::string, std::string>{{"notes.txt", "mine"}}));
  EXPECT_EQ(readFile((outside / "precious.txt").string()), "precious\n");
  EXPECT_THROW(runtime::removeOutputs(run.string(), {"../outside"}), std::logic_error);
  EXPECT_THROW(runtime::removeOutputs(run.string(), {".."}), std::logic_error);
  EXPECT_TRUE(fs::exists(outside / "precious.txt"));
}

}  // namespace
}  // namespace qplan
