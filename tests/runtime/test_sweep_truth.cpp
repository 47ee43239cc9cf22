// `qplan sweep` and `qplan merge` tell the truth (issue #20): a complete job
// that lost an output is run again, not skipped; a merge that would lose a
// seed's test episodes fails unless --allow-partial, and then says so; a
// report script that is missing or fails is exit 1, naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "bench_scratch.hpp"
#include "sweep_test_support.hpp"

namespace fs = std::filesystem;
using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

const std::string kTinyTraining =
    "set: [training.episodes=40, training.eval_episodes=10, training.test_episodes=30]\n";

}  // namespace

TEST(SweepTruth, ACompleteJobThatLostAnOutputIsRunAgainNotSkipped) {
  BenchScratch s("sweep-lost");
  const std::string sweep =
      s.write("s.yaml", "command: train\nconfigs: {empty: " + kSrc +
                            "/configs/paper/empty.yaml}\nseeds: [1]\n" + kTinyTraining);
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const std::string id = lines(runQplan("sweep '" + sweep + "' --list").output).at(0);
  const std::string job = out + "/jobs/" + id;
  const std::string weights = readText(job + "/weights.qpw");
  ASSERT_FALSE(weights.empty());
  for (const char* lost : {"weights.qpw", "summary.json"}) {
    fs::remove(job + "/" + lost);
    ASSERT_EQ(readJson(job + "/run.json")["state"], "complete");
    const auto again = runQplan("sweep '" + sweep + "' --out '" + out + "'");
    EXPECT_EQ(again.rc, 0) << again.output;
    EXPECT_NE(again.output.find(id + ": run.json says complete, but " + job + "/" + lost +
                                " is missing: running it again"),
              std::string::npos)
        << again.output;
    EXPECT_EQ(again.output.find("complete, skipped"), std::string::npos) << again.output;
    EXPECT_EQ(readText(job + "/weights.qpw"), weights);  // the same run, made again
    EXPECT_EQ(readJson(job + "/run.json")["state"], "complete");
  }
  const auto skipped = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  EXPECT_NE(skipped.output.find(id + ": complete, skipped"), std::string::npos) << skipped.output;
}

TEST(SweepTruth, AMergeMissingATestEpisodeFileFailsNamingItUnlessPartialIsAllowed) {
  BenchScratch s("merge-lost-episodes");
  const std::string sweep = s.write("s.yaml",
                                    "command: curriculum\n"
                                    "configs: {paper: " +
                                        kSrc +
                                        "/configs/paper/curriculum.yaml}\n"
                                        "algorithms: [double_q_tabular]\n"
                                        "seeds: [1, 2]\n" +
                                        kTinyTraining);
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const auto ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  ASSERT_EQ(ids.size(), 2u);
  const std::string lost = "jobs/" + ids[1] + "/double_q_tabular/sparse/test_episodes.jsonl.gz";
  ASSERT_TRUE(fs::remove(out + "/" + lost));

  const auto refused = runQplan("merge '" + out + "'");
  EXPECT_EQ(refused.rc, 1) << refused.output;
  EXPECT_NE(refused.output.find(out + "/" + lost + " is missing"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("nothing merged"), std::string::npos) << refused.output;
  // The advice: the sweep itself runs such a job again (no folder to remove).
  EXPECT_NE(refused.output.find("run qplan sweep " + s.dir.string() + "/s.yaml --out " + out +
                                ": it runs such jobs again; or give --allow-partial"),
            std::string::npos)
      << refused.output;
  EXPECT_EQ(refused.output.find("remove their folders"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(out + "/merged"));
  EXPECT_FALSE(fs::exists(out + "/merged.partial"));

  const auto partial = runQplan("merge '" + out + "' --allow-partial");
  ASSERT_EQ(partial.rc, 0) << partial.output;
  EXPECT_NE(partial.output.find(lost + " is missing"), std::string::npos) << partial.output;
  EXPECT_NE(partial.output.find("left out of the merged episodes"), std::string::npos)
      << partial.output;
  const auto table = readJson(out + "/merged/table.json");
  EXPECT_EQ(table["missing_files"], nlohmann::json::array({lost}));
  EXPECT_NE(readText(out + "/merged/table.md").find("merged episodes are partial"),
            std::string::npos);

  // The sweep sees the job as incomplete and runs it again; then all merge.
  const auto rerun = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  EXPECT_EQ(rerun.rc, 0) << rerun.output;
  EXPECT_NE(rerun.output.find(ids[1] + ": run.json says complete, but"), std::string::npos)
      << rerun.output;
  EXPECT_NE(rerun.output.find(ids[0] + ": complete, skipped"), std::string::npos) << rerun.output;
  EXPECT_TRUE(fs::exists(out + "/" + lost));
  const auto whole = runQplan("merge '" + out + "'");
  EXPECT_EQ(whole.rc, 0) << whole.output;
  EXPECT_FALSE(readJson(out + "/merged/table.json").contains("missing_files"));
}

TEST(SweepTruth, AReportScriptThatIsMissingOrFailsIsExitOneNamingIt) {
  BenchScratch s("merge-report-fails");
  const std::string sweep =
      s.write("s.yaml", "command: train\nconfigs: {empty: " + kSrc +
                            "/configs/paper/empty.yaml}\nseeds: [1]\n" + kTinyTraining);
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const std::string missing = s.dir.string() + "/no_such_report.py";
  const auto none = runQplan("merge '" + out + "'", ".");
  ASSERT_EQ(none.rc, 0) << none.output;  // the installed script, as before
  const auto absent = runCommand("QPLAN_SWEEP_REPORT_SCRIPT='" + missing + "' '" + QPLAN_BINARY +
                                 "' merge '" + out + "'");
  EXPECT_EQ(absent.rc, 1) << absent.output;  // python's own code was 2
  EXPECT_NE(absent.output.find("the report script " + missing + " is not a file"),
            std::string::npos)
      << absent.output;
  const std::string six = s.write("six.py", "import sys\nsys.exit(6)\n");
  const auto failing = runCommand("QPLAN_SWEEP_REPORT_SCRIPT='" + six + "' '" + QPLAN_BINARY +
                                  "' merge '" + out + "'");
  EXPECT_EQ(failing.rc, 1) << failing.output;  // the script's 6 was passed on
  EXPECT_NE(failing.output.find("the report script " + six + " exited with code 6"),
            std::string::npos)
      << failing.output;
  EXPECT_TRUE(fs::exists(out + "/merged/table.json"));  // the table is merged all the same
}

TEST(SweepTruth, AJobFolderOrLockThatIsALinkOutOfTheSweepIsNeverUsed) {
  BenchScratch s("sweep-link");
  const std::string sweep =
      s.write("s.yaml", "command: train\nconfigs: {empty: " + kSrc +
                            "/configs/paper/empty.yaml}\nseeds: [1, 2]\n" + kTinyTraining);
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const auto ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  ASSERT_EQ(ids.size(), 2u);
  // A victim folder elsewhere, holding a complete run of another job: the
  // job folder replaced by a link to it, and the other job's lock by a link
  // to a victim file.
  const std::string victim = s.dir.string() + "/victim";
  fs::rename(out + "/jobs/" + ids[0], victim);
  fs::remove(victim + "/weights.qpw");  // would make the sweep run it again there
  const std::string victim_file = s.write("precious.txt", "precious\n");
  fs::create_directory_symlink(victim, out + "/jobs/" + ids[0]);
  fs::remove_all(out + "/jobs/" + ids[1]);
  fs::remove(out + "/jobs/" + ids[1] + ".lock");
  fs::create_symlink(victim_file, out + "/jobs/" + ids[1] + ".lock");
  std::vector<std::string> before;
  for (const auto& e : fs::directory_iterator(victim)) before.push_back(e.path().filename());
  const auto r = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  EXPECT_EQ(r.rc, 1) << r.output;  // both jobs failed
  EXPECT_NE(r.output.find(out + "/jobs/" + ids[0] + " is a symbolic link"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(ids[1] + ".lock"), std::string::npos) << r.output;
  std::vector<std::string> after;
  for (const auto& e : fs::directory_iterator(victim)) after.push_back(e.path().filename());
  EXPECT_EQ(after, before) << "the linked folder was changed";
  EXPECT_EQ(readText(victim_file), "precious\n");
}

TEST(SweepTruth, AMergeRefusesAnAlgorithmOrStageOfACurriculumRecordThatIsNotAName) {
  BenchScratch s("merge-curriculum-names");
  const std::string sweep = s.write("s.yaml",
                                    "command: curriculum\n"
                                    "configs: {paper: " +
                                        kSrc +
                                        "/configs/paper/curriculum.yaml}\n"
                                        "algorithms: [double_q_tabular]\n"
                                        "seeds: [1]\n" +
                                        kTinyTraining);
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const std::string id = lines(runQplan("sweep '" + sweep + "' --list").output).at(0);
  const std::string path = out + "/jobs/" + id + "/curriculum.json";
  const std::string original = readText(path);
  for (const char* key : {"algorithm", "stage"}) {
    auto record = nlohmann::json::parse(original);
    record["runs"][0][key] = "../../../../EVIL";
    std::ofstream(path) << record.dump(2) << "\n";
    const auto merge = runQplan("merge '" + out + "'");
    EXPECT_EQ(merge.rc, 4) << merge.output;
    EXPECT_NE(merge.output.find(path + ": runs[0]." + std::string(key) +
                                ": '../../../../EVIL' holds '/'"),
              std::string::npos)
        << merge.output;
    EXPECT_FALSE(fs::exists(out + "/merged"));
    EXPECT_FALSE(fs::exists(s.dir / "EVIL.jsonl.gz"));
  }
  // A stage folder that is not the run's algorithm/stage.
  auto record = nlohmann::json::parse(original);
  record["runs"][0]["dir"] = "../../../other";
  std::ofstream(path) << record.dump(2) << "\n";
  const auto moved = runQplan("merge '" + out + "'");
  EXPECT_EQ(moved.rc, 4) << moved.output;
  EXPECT_NE(moved.output.find("runs[0].dir: '../../../other', expected 'double_q_tabular/"),
            std::string::npos)
      << moved.output;
  std::ofstream(path) << original;
  EXPECT_EQ(runQplan("merge '" + out + "'").rc, 0);
}
