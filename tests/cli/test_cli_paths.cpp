// Issue #20, docs/reliability.md "Names are not paths" and "Outputs never
// follow a planted link": names from configs never become paths out of
// --out, --overwrite never deletes another run's files, a link planted under
// a partial name is never written through, --resume tells the truth.
#include <sys/stat.h>
#include <unistd.h>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;
namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::snapshot;
using qplan_test::TempDir;
using qplan_test::writeFile;

/// A one-stage curriculum of the tiny config; `stage` and `algorithm` are
/// written into the YAML as given (quoted).
std::string tinyCurriculum(const std::string& stage, const std::string& algorithm) {
  return "name: tiny\nseed: 1\nstages:\n  '" + stage + "': {config: tiny.yaml}\nalgorithms:\n  '" +
         algorithm + "': {}\n";
}

class Paths : public Cli {
 protected:
  /// A complete tiny training run beside the test's --out folders: the
  /// victim whose files must survive everything below.
  void makeVictim() {
    victim_ = dir_.path().string() + "/victimrun";
    trainInto(victim_);
    before_ = snapshot(victim_);
    ASSERT_TRUE(before_.count("weights.qpw"));
  }
  void expectVictimUntouched() {
    ASSERT_TRUE(fs::is_directory(victim_));
    EXPECT_EQ(snapshot(victim_), before_) << "the other run's files changed";
  }
  /// A tiny run whose manifest says running, as a killed run's does; its folder.
  std::string interruptedRun() {
    const std::string out = dir_.path().string() + "/run";
    trainInto(out);
    nlohmann::json manifest = nlohmann::json::parse(readFile(out + "/run.json"));
    manifest["state"] = "running";
    writeFile(out + "/run.json", manifest.dump(2));
    return out;
  }
  std::string victim_;
  std::map<std::string, std::string> before_;
};

/// A consistent format-2 checkpoint index of round 1, naming its folder
/// checkpoints/round-000001 (the tests change one field of it).
nlohmann::json checkpointIndex() {
  return {{"format", 2},
          {"dir", "checkpoints/round-000001"},
          {"episode", 20},
          {"env_steps", 900},
          {"round", 1},
          {"counted_episodes", 20},
          {"episodes_run", 20},
          {"blocked_starts", 0},
          {"loss_sum_bits", 0},
          {"loss_count", 0},
          {"best_success_bits", 0},
          {"best_ratio_bits", 0},
          {"best_round", 0},
          {"has_best", false},
          {"wall_seconds", 0.0},
          {"explore_rng", {1, 2, 3, 4}},
          {"replay_rng", {1, 2, 3, 4}},
          {"learn_calls", 10},
          {"progress_names", {"exploitation_rate"}},
          {"rounds", {{1, 10, 900, 20, {0}, 0, 0, 0}}}};
}

// ---- Names are not paths ----------------------------------------------------

TEST_F(Paths, CurriculumStageAndAlgorithmNamesThatArePathsAreConfigErrorsBeforeWriting) {
  makeVictim();
  const std::string out = dir_.path().string() + "/runs/cur";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"../../victimrun", "double_bp_q"},
      {"empty", "../x"},
      {"a/b", "double_bp_q"},
      {"..", "double_bp_q"},
      {"empty", "."},
      {"a,b", "double_bp_q"},
      {std::string(300, 's'), "double_bp_q"}};
  for (const auto& [stage, algorithm] : cases) {
    const std::string file = writeConfig("cur.yaml", tinyCurriculum(stage, algorithm));
    const RunResult r = runQplan({"curriculum", file, "--out", out, "--quiet", "--no-report"});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_CONTAINS(r.err, file + ":");
    EXPECT_CONTAINS(r.err, stage == "empty" ? "algorithm name" : "stage name");
    EXPECT_CONTAINS(r.err, "A-Z a-z 0-9 . _ + -");
    EXPECT_FALSE(fs::exists(dir_.path().string() + "/runs"))
        << "something was written: " << describe(r);
    EXPECT_FALSE(fs::exists(dir_.path().string() + "/x"));
  }
  expectVictimUntouched();
}

TEST_F(Paths, CurriculumOverwriteWithAStageNamedAfterAnotherRunDeletesNothing) {
  makeVictim();
  // A real curriculum run first, so that --overwrite has a manifest to accept.
  const std::string out = dir_.path().string() + "/runs/cur";
  const std::string good = writeConfig("good.yaml", tinyCurriculum("empty", "double_bp_q"));
  RunResult r = runQplan({"curriculum", good, "--out", out, "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto run_before = snapshot(out);
  const std::string evil = writeConfig("evil.yaml", tinyCurriculum("../../victimrun", "x"));
  r = runQplan({"curriculum", evil, "--out", out, "--quiet", "--no-report", "--overwrite"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, "../../victimrun");
  expectVictimUntouched();
  EXPECT_EQ(snapshot(out), run_before) << "the refused command changed --out";
}

TEST_F(Paths, CurriculumStageFoldersThatAreLinksOutOfOutAreRefused) {
  makeVictim();
  const std::string out = dir_.path().string() + "/cur";
  const std::string good = writeConfig("good.yaml", tinyCurriculum("empty", "double_bp_q"));
  RunResult r = runQplan({"curriculum", good, "--out", out, "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  // The algorithm folder replaced by a link to the victim's parent, whose
  // `empty` would then be the victim: --overwrite must not go through it.
  fs::remove_all(out + "/double_bp_q");
  fs::create_directory(dir_.path().string() + "/elsewhere");
  fs::create_directory_symlink(victim_, dir_.path().string() + "/elsewhere/empty");
  fs::create_directory_symlink(dir_.path().string() + "/elsewhere", out + "/double_bp_q");
  for (const char* mode : {"--overwrite", "--resume"}) {
    r = runQplan({"curriculum", good, "--out", out, "--quiet", "--no-report", mode});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_CONTAINS(r.err, "symbolic link");
    EXPECT_CONTAINS(r.err, out + "/double_bp_q");
    expectVictimUntouched();
  }
}

// ---- Resume tells the truth --------------------------------------------------

TEST_F(Paths, ResumingACompleteCurriculumIsRefusedAndChangesNothing) {
  const std::string out = dir_.path().string() + "/cur";
  const std::string good = writeConfig("good.yaml", tinyCurriculum("empty", "double_bp_q"));
  RunResult r = runQplan({"curriculum", good, "--out", out, "--quiet", "--no-report"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto before = snapshot(out);
  r = runQplan({"curriculum", good, "--out", out, "--quiet", "--no-report", "--resume"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, "already complete");
  EXPECT_EQ(snapshot(out), before);
}

TEST_F(Paths, ACheckpointIndexNamingAFolderOutsideTheRunIsRefused) {
  makeVictim();
  // An interrupted run: the manifest says running, the index points away.
  const std::string out = interruptedRun();
  fs::create_directories(victim_ + "/checkpoints/round-000001");
  before_ = snapshot(victim_);
  nlohmann::json index = checkpointIndex();
  index["dir"] = "../victimrun/checkpoints/round-000001";
  writeFile(out + "/checkpoint.json", index.dump());
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--resume"});
  EXPECT_EQ(r.exit_code, 4) << describe(r);
  EXPECT_CONTAINS(r.err, out + "/checkpoint.json");
  EXPECT_CONTAINS(r.err, "../victimrun/checkpoints/round-000001");
  EXPECT_CONTAINS(r.err, "checkpoints/round-000001 inside the run folder");
  expectVictimUntouched();
}

TEST_F(Paths, ACheckpointFolderThatIsALinkOutOfTheRunIsRefusedBeforeTraining) {
  makeVictim();
  const std::string out = interruptedRun();
  // Checkpoints are written there and older ones removed: through this link
  // the victim's files would go.
  fs::create_directory_symlink(victim_, out + "/checkpoints");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--resume"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, out + "/checkpoints is a symbolic link");
  expectVictimUntouched();
}

TEST_F(Paths, ACheckpointIndexWithWrongCountsNamesOrFormatIsRefused) {
  const std::string out = interruptedRun();
  fs::create_directories(out + "/checkpoints/round-000001");
  const nlohmann::json good = checkpointIndex();
  const auto refused = [&](const nlohmann::json& index, const std::string& why) {
    writeFile(out + "/checkpoint.json", index.dump());
    const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--resume"});
    EXPECT_EQ(r.exit_code, 4) << describe(r);
    EXPECT_CONTAINS(r.err, out + "/checkpoint.json");
    EXPECT_CONTAINS(r.err, why);
  };
  nlohmann::json index = good;
  index["learn_calls"] = 7;
  refused(index, "learn_calls 7 is below the last round's 10");
  index = good;
  index["rounds"] = {{1, 10, 900, 20, {0}, 0, 0, 0}, {2, 10, 950, 21, {0}, 0, 0, 0}};
  index["round"] = 2;
  index["dir"] = "checkpoints/round-000002";
  fs::create_directories(out + "/checkpoints/round-000002");
  refused(index, "round 2 has learn_calls 10, not more than the round before it");
  index = good;
  index["progress_names"] = {"BAD,col"};
  refused(index, "progress_names: progress value name 'BAD,col'");
  index = good;
  index["format"] = 1;
  refused(index, "checkpoint format 1, this qplan reads 2");
}

// ---- Outputs never follow a planted link ---------------------------------------

TEST_F(Paths, APartialFilePlantedAsALinkIsNeverWrittenThroughByTrain) {
  const std::string outside = dir_.file("precious.txt");
  writeFile(outside, "precious\n");
  const std::string out = dir_.path().string() + "/run";
  trainInto(out);
  // Every partial name train writes through, planted as a link to the outside
  // file; --overwrite must remove the links themselves, never the target.
  for (const char* name : {"weights.qpw", "metrics.csv", "summary.json", "config.yaml", "run.json",
                           "test_episodes.jsonl.gz"})
    fs::create_symlink(outside, out + "/" + name + ".partial");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--overwrite"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(readFile(outside), "precious\n");
  EXPECT_TRUE(noPartialFilesIn(out));
}

// ---- The report step says what failed ---------------------------------------

TEST_F(Paths, AReportScriptThatIsMissingOrFailsIsExitOneNamingIt) {
  const std::string out = dir_.path().string() + "/cur";
  const std::string good = writeConfig("good.yaml", tinyCurriculum("empty", "double_bp_q"));
  const std::string six = writeConfig("six.py", "import sys\nsys.exit(6)\n");
  const std::string missing = dir_.path().string() + "/no_such_report.py";
  // The curriculum trains, then its report step fails: exit 1, naming the script.
  RunResult r = runQplan({"curriculum", good, "--out", out, "--quiet"},
                         "QPLAN_REPORT_SCRIPT=" + shellQuote(six));
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_CONTAINS(r.err, "the report script " + six + " exited with code 6");
  EXPECT_EQ(nlohmann::json::parse(readFile(out + "/run.json"))["state"], "complete");
  for (const auto& [script, how] : std::vector<std::pair<std::string, std::string>>{
           {six, "exited with code 6"}, {missing, "is not a file"}}) {
    r = runQplan({"report", out}, "QPLAN_REPORT_SCRIPT=" + shellQuote(script));
    EXPECT_EQ(r.exit_code, 1) << describe(r);
    EXPECT_CONTAINS(r.err, "the report script " + script + " " + how);
  }
}

}  // namespace
