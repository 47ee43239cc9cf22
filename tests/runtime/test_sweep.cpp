// `qplan sweep` and `qplan merge` on train jobs (issue #13): stable job ids,
// the shard split of the job list, skip / resume / refusal of a changed
// config, the per-job lock, the table over seeds and partial merges.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "bench_scratch.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/stats.hpp"
#include "qplan/runtime/sweep_file.hpp"
#include "sweep_test_support.hpp"

namespace fs = std::filesystem;
using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

/// A train sweep of tiny runs of the paper's empty stage (a fraction of a
/// second each).
std::string trainSweep(const std::string& config, const std::string& seeds,
                       const std::string& extra = "") {
  return "command: train\n"
         "configs: {empty: " +
         config +
         "}\n"
         "seeds: " +
         seeds +
         "\n"
         "set: [training.episodes=60, training.eval_episodes=20, training.test_episodes=50]\n" +
         extra;
}

std::string configError(const std::string& path) {
  try {
    qplan::runtime::readSweepFile(path);
  } catch (const qplan::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(SweepFile, AJobIdDependsOnlyOnTheJob) {
  BenchScratch s("sweep-ids");
  const std::string config = kSrc + "/configs/paper/empty.yaml";
  const auto two = qplan::runtime::readSweepFile(s.write("a.yaml", trainSweep(config, "[1, 2]")));
  const auto three =
      qplan::runtime::readSweepFile(s.write("b.yaml", trainSweep(config, "[1, 2, 3]")));
  ASSERT_EQ(two.jobs.size(), 2u);
  ASSERT_EQ(three.jobs.size(), 3u);
  // Another file name, one more seed: the same jobs keep their ids.
  EXPECT_EQ(two.jobs[0].id, three.jobs[0].id);
  EXPECT_EQ(two.jobs[1].id, three.jobs[1].id);
  EXPECT_NE(two.jobs[0].id, two.jobs[1].id);
  EXPECT_EQ(two.jobs[0].id.rfind("train-empty-s1-", 0), 0u) << two.jobs[0].id;
  // Another override is another job.
  const auto other = qplan::runtime::readSweepFile(
      s.write("c.yaml", trainSweep(config, "[1, 2]", "variants: {lr: [policy.lr=0.002]}\n")));
  EXPECT_NE(other.jobs[0].id, two.jobs[0].id);
  EXPECT_EQ(other.jobs[0].id.rfind("train-empty-lr-s1-", 0), 0u) << other.jobs[0].id;
  EXPECT_EQ(other.jobs[0].overrides.back(), "policy.lr=0.002");
}

TEST(SweepFile, TheGridIsTheProductOfItsAxes) {
  BenchScratch s("sweep-grid");
  const auto sweep = qplan::runtime::readSweepFile(
      s.write("c.yaml",
              "command: curriculum\n"
              "configs: {paper: " +
                  kSrc + "/configs/paper/curriculum.yaml, qplan: " + kSrc +
                  "/configs/qplan/curriculum.yaml}\n"
                  "algorithms: [double_bp_q, double_q_tabular]\n"
                  "seeds: [1, 2, 3]\n"));
  ASSERT_EQ(sweep.jobs.size(), 12u);
  std::set<std::string> ids;
  for (const auto& j : sweep.jobs) ids.insert(j.id);
  EXPECT_EQ(ids.size(), 12u);
  // Seeds innermost: the --list order, which --shard deals out.
  EXPECT_EQ(sweep.jobs[0].seed, 1);
  EXPECT_EQ(sweep.jobs[1].seed, 2);
  EXPECT_EQ(sweep.jobs[3].algorithm, "double_q_tabular");
  EXPECT_EQ(sweep.jobs[6].config_label, "qplan");
  const auto args = sweep.jobs[0].arguments("OUT", false);
  const std::vector<std::string> expected{"curriculum",  sweep.jobs[0].config, "--out",  "OUT",
                                          "--quiet",     "--no-report",        "--seed", "1",
                                          "--algorithm", "double_bp_q"};
  EXPECT_EQ(args, expected);
  EXPECT_EQ(sweep.jobs[0].arguments("OUT", true).back(), "--resume");
}

TEST(SweepFile, AListOfConfigsIsLabelledByFolderAndStem) {
  BenchScratch s("sweep-list");
  const auto one = qplan::runtime::readSweepFile(
      s.write("a.yaml", "command: train\nconfigs: [" + kSrc + "/configs/paper/empty.yaml, " + kSrc +
                            "/configs/paper/sparse.yaml]\n"));
  ASSERT_EQ(one.jobs.size(), 2u);
  EXPECT_EQ(one.jobs[0].config_label, "paper-empty");
  EXPECT_EQ(one.jobs[1].config_label, "paper-sparse");
  const auto two = qplan::runtime::readSweepFile(s.write(
      "b.yaml", "command: curriculum\nconfigs: [" + kSrc + "/configs/paper/curriculum.yaml, " +
                    kSrc + "/configs/qplan/curriculum.yaml]\n"));
  ASSERT_EQ(two.jobs.size(), 2u);
  EXPECT_EQ(two.jobs[0].config_label, "paper-curriculum");
  EXPECT_EQ(two.jobs[1].config_label, "qplan-curriculum");
  EXPECT_EQ(two.jobs[0].seed, -1);  // no seeds: the config's own
  EXPECT_NE(configError(s.write("c.yaml", "command: train\nconfigs: [" + kSrc +
                                              "/configs/paper/empty.yaml, " + kSrc +
                                              "/configs/paper/empty.yaml]\n"))
                .find("two configs get the label"),
            std::string::npos);
}

TEST(SweepFile, BadInputIsAConfigErrorNamingTheKey) {
  BenchScratch s("sweep-bad");
  const std::string config = kSrc + "/configs/paper/empty.yaml";
  const auto error_of = [&](const std::string& name, const std::string& text) {
    return configError(s.write(name, text));
  };
  EXPECT_NE(error_of("a.yaml", trainSweep(config, "[1]", "seed: 3\n")).find("seed"),
            std::string::npos);  // a misspelt key is not ignored
  EXPECT_NE(error_of("b.yaml", trainSweep(config, "[1]", "shards: 2\n")).find("shards"),
            std::string::npos);
  EXPECT_NE(
      error_of("c.yaml", trainSweep(config, "[1]", "algorithms: [x]\n")).find("not a grid axis"),
      std::string::npos);
  EXPECT_NE(error_of("d.yaml", trainSweep(config, "[1, 1]")).find("twice"), std::string::npos);
  EXPECT_NE(
      error_of("e.yaml", trainSweep(s.dir.string() + "/none.yaml", "[1]")).find("no such file"),
      std::string::npos);
  EXPECT_NE(error_of("f.yaml", "configs: {a: " + config + "}\n").find("command"),
            std::string::npos);
  EXPECT_NE(error_of("g.yaml", trainSweep(config, "[-4]")).find("seeds"), std::string::npos);
  const std::string no_key =
      error_of("h.yaml", trainSweep(config, "[1]", "variants: {bad/name: []}\n"));
  EXPECT_NE(no_key.find("variant name"), std::string::npos) << no_key;
  // The message names the file.
  EXPECT_NE(error_of("i.yaml", trainSweep(config, "[1]", "typo: 1\n")).find("i.yaml"),
            std::string::npos);
}

TEST(Sweep, ShardsDealTheJobsOutWithoutOverlap) {
  BenchScratch s("sweep-shards");
  const std::string sweep =
      s.write("s.yaml", trainSweep(kSrc + "/configs/paper/empty.yaml", "[1, 2, 3, 4, 5]"));
  const auto all = runQplan("sweep '" + sweep + "' --list");
  ASSERT_EQ(all.rc, 0) << all.output;
  const auto all_ids = lines(all.output);
  ASSERT_EQ(all_ids.size(), 5u);
  std::vector<std::string> dealt;
  for (int i = 0; i < 3; ++i) {
    const auto r = runQplan("sweep '" + sweep + "' --list --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.rc, 0) << r.output;
    const auto ids = lines(r.output);
    for (std::size_t k = 0; k < ids.size(); ++k) EXPECT_EQ(ids[k], all_ids[i + 3 * k]);
    dealt.insert(dealt.end(), ids.begin(), ids.end());
  }
  std::sort(dealt.begin(), dealt.end());
  auto sorted = all_ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(dealt, sorted);
  for (const char* bad : {"3/3", "1", "-1/2", "a/b", "1/0"}) {
    const auto r = runQplan("sweep '" + sweep + "' --list --shard " + bad);
    EXPECT_EQ(r.rc, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
  }
  const auto unknown = runQplan("sweep '" + sweep + "' --job nope");
  EXPECT_EQ(unknown.rc, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--job nope"), std::string::npos) << unknown.output;
}

TEST(Sweep, SkipsCompleteJobsResumesInterruptedOnesAndRefusesAChangedConfig) {
  BenchScratch s("sweep-resume");
  // A private copy of the config, to change it under the sweep.
  const std::string config = s.dir.string() + "/empty.yaml";
  std::ofstream(config) << "base: " << kSrc << "/configs/paper/empty.yaml\n";
  const std::string sweep = s.write("s.yaml", trainSweep(config, "[1, 2]"));
  const std::string out = s.dir.string() + "/out";
  const auto first = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  ASSERT_EQ(first.rc, 0) << first.output;
  const auto ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  ASSERT_EQ(ids.size(), 2u);
  const std::string job = out + "/jobs/" + ids[0];
  const std::string weights = readText(job + "/weights.qpw");
  const auto summary = readJson(job + "/summary.json");
  EXPECT_EQ(readJson(job + "/run.json")["state"], "complete");
  EXPECT_TRUE(fs::exists(out + "/logs/" + ids[0] + ".json"));
  EXPECT_TRUE(fs::exists(out + "/sweep.json"));

  const auto again = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  ASSERT_EQ(again.rc, 0) << again.output;
  EXPECT_NE(again.output.find(ids[0] + ": complete, skipped"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find(ids[1] + ": complete, skipped"), std::string::npos) << again.output;

  // An interrupted job (the manifest of a killed run says running) resumes,
  // here from its last checkpoint or from the start, to the same result.
  auto manifest = readJson(job + "/run.json");
  manifest["state"] = "running";
  std::ofstream(job + "/run.json") << manifest.dump(2);
  const auto resumed = runQplan("sweep '" + sweep + "' --out '" + out + "' --job " + ids[0]);
  ASSERT_EQ(resumed.rc, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(ids[0] + ": resuming"), std::string::npos) << resumed.output;
  EXPECT_EQ(readJson(job + "/run.json")["state"], "complete");
  EXPECT_EQ(readText(job + "/weights.qpw"), weights);
  auto test_after = readJson(job + "/summary.json")["test"], test_before = summary["test"];
  test_after.erase("wall_seconds");
  test_before.erase("wall_seconds");
  EXPECT_EQ(test_after, test_before);

  // The config changed under the same job: refused, never silently skipped.
  std::ofstream(config, std::ios::app) << "policy: {lr: 0.0031}\n";
  const auto changed = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  EXPECT_EQ(changed.rc, 1) << changed.output;
  EXPECT_NE(changed.output.find("config file changed"), std::string::npos) << changed.output;

  // Another sweep into the same folder is refused.
  const std::string other = s.write("o.yaml", trainSweep(config, "[7]"));
  const auto refused = runQplan("sweep '" + other + "' --out '" + out + "'");
  EXPECT_EQ(refused.rc, 2) << refused.output;
  EXPECT_NE(refused.output.find("another sweep"), std::string::npos) << refused.output;
}

TEST(Sweep, AJobLockedByAnotherProcessIsNotRun) {
  BenchScratch s("sweep-lock");
  const std::string sweep =
      s.write("s.yaml", trainSweep(kSrc + "/configs/paper/empty.yaml", "[1]"));
  const std::string out = s.dir.string() + "/out";
  const auto id = lines(runQplan("sweep '" + sweep + "' --list").output).at(0);
  fs::create_directories(out + "/jobs");
  const int fd = ::open((out + "/jobs/" + id + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto busy = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  ::close(fd);
  EXPECT_EQ(busy.rc, 1) << busy.output;
  EXPECT_NE(busy.output.find("busy"), std::string::npos) << busy.output;
  EXPECT_FALSE(fs::exists(out + "/jobs/" + id + "/run.json"));
  EXPECT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
}

TEST(Merge, TheTableGivesMeanSdAndATIntervalOverSeeds) {
  BenchScratch s("merge-table");
  const std::string sweep =
      s.write("s.yaml", trainSweep(kSrc + "/configs/paper/empty.yaml", "[1, 2, 3]",
                                   "variants: {base: [], lr: [policy.lr=0.002]}\n"));
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const auto merged = runQplan("merge '" + out + "'");
  ASSERT_EQ(merged.rc, 0) << merged.output;
  const auto table = readJson(out + "/merged/table.json");
  ASSERT_EQ(table["rows"].size(), 2u);
  const auto sweep_record = qplan::runtime::readSweepFile(sweep);
  for (const auto& row : table["rows"]) {
    // The values are the jobs' own test success rates, in seed order.
    std::vector<double> values;
    for (const auto& j : sweep_record.jobs)
      if (j.variant == row["variant"])
        values.push_back(readJson(out + "/jobs/" + j.id + "/summary.json")["test"]["success_rate"]
                             .get<double>());
    ASSERT_EQ(values.size(), 3u);
    EXPECT_EQ(row["success"]["values"].get<std::vector<double>>(), values);
    const double mean = (values[0] + values[1] + values[2]) / 3;
    double ss = 0;
    for (double v : values) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / 2);
    EXPECT_NEAR(row["success"]["mean"].get<double>(), mean, 1e-12);
    EXPECT_NEAR(row["success"]["sd"].get<double>(), sd, 1e-12);
    const double half = 4.3027 * sd / std::sqrt(3.0);  // t(0.975, 2 df)
    EXPECT_NEAR(row["success"]["ci95"][0].get<double>(), std::max(0.0, mean - half), 1e-12);
    EXPECT_NEAR(row["success"]["ci95"][1].get<double>(), std::min(1.0, mean + half), 1e-12);
    EXPECT_EQ(row["n"], 3);
    EXPECT_EQ(row["seeds"], nlohmann::json::array({1, 2, 3}));
    EXPECT_EQ(row["stage"], "empty");
    EXPECT_EQ(row["algorithm"], "double_bp_q");
  }
  EXPECT_TRUE(fs::exists(out + "/merged/table.csv"));
  EXPECT_TRUE(fs::exists(out + "/merged/table.md"));
  EXPECT_TRUE(fs::exists(out + "/merged/report.md"));
  // The same sweep, scheduled another way, merges to the same table.
  const std::string out2 = s.dir.string() + "/out2";
  for (int i = 0; i < 4; ++i)
    ASSERT_EQ(
        runQplan("sweep '" + sweep + "' --out '" + out2 + "' --shard " + std::to_string(i) + "/4")
            .rc,
        0);
  ASSERT_EQ(runQplan("merge '" + out2 + "'").rc, 0);
  EXPECT_EQ(readText(out2 + "/merged/table.csv"), readText(out + "/merged/table.csv"));
}

TEST(Merge, NamesMissingAndFailedJobsAndMergesPartiallyOnlyWhenAsked) {
  BenchScratch s("merge-partial");
  const std::string sweep =
      s.write("s.yaml", trainSweep(kSrc + "/configs/paper/empty.yaml", "[1, 2, 3]"));
  const std::string out = s.dir.string() + "/out";
  ASSERT_EQ(runQplan("sweep '" + sweep + "' --out '" + out + "'").rc, 0);
  const auto ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  fs::remove_all(out + "/jobs/" + ids[1]);
  auto manifest = readJson(out + "/jobs/" + ids[2] + "/run.json");
  manifest["state"] = "failed";
  manifest["error"] = "something went wrong";
  std::ofstream(out + "/jobs/" + ids[2] + "/run.json") << manifest.dump(2);

  const auto refused = runQplan("merge '" + out + "'");
  EXPECT_EQ(refused.rc, 1) << refused.output;
  EXPECT_NE(refused.output.find(ids[1] + " is missing"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find(ids[2] + " is failed"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(out + "/merged"));

  const auto partial = runQplan("merge '" + out + "' --allow-partial");
  ASSERT_EQ(partial.rc, 0) << partial.output;
  const auto table = readJson(out + "/merged/table.json");
  EXPECT_EQ(table["rows"][0]["n"], 1);
  EXPECT_EQ(table["missing"], nlohmann::json::array({ids[1]}));
  EXPECT_EQ(table["failed"], nlohmann::json::array({ids[2]}));
  EXPECT_NE(readText(out + "/merged/table.md").find("partial merge"), std::string::npos);

  const auto not_a_sweep = runQplan("merge '" + s.dir.string() + "'");
  EXPECT_EQ(not_a_sweep.rc, 2) << not_a_sweep.output;
  EXPECT_NE(not_a_sweep.output.find("sweep.json"), std::string::npos) << not_a_sweep.output;
}

TEST(Merge, ACurriculumSweepsEpisodesAreMergedAndReplay) {
  BenchScratch s("merge-episodes");
  const std::string sweep = s.write("s.yaml",
                                    "command: curriculum\n"
                                    "configs: {paper: " +
                                        kSrc +
                                        "/configs/paper/curriculum.yaml}\n"
                                        "algorithms: [double_q_tabular]\n"
                                        "seeds: [1, 2]\n"
                                        "set: [training.episodes=40, training.eval_episodes=10, "
                                        "training.test_episodes=30]\n");
  const std::string out = s.dir.string() + "/out";
  const auto run = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  ASSERT_EQ(run.rc, 0) << run.output;
  const auto merged = runQplan("merge '" + out + "'");
  ASSERT_EQ(merged.rc, 0) << merged.output;
  const auto table = readJson(out + "/merged/table.json");
  ASSERT_EQ(table["rows"].size(), 4u);  // empty, sparse, dense, special
  EXPECT_TRUE(table.contains("paper"));
  for (const auto& row : table["rows"]) {
    EXPECT_EQ(row["dirs"].size(), 2u);
    const std::string dump = out + "/merged/episodes/paper-double_q_tabular-" +
                             row["stage"].get<std::string>() + ".jsonl.gz";
    ASSERT_TRUE(fs::exists(dump)) << dump;
    const auto verify = runCommand(std::string(QPLAN_SYSTEM_PYTHON) + " '" + kSrc +
                                   "/scripts/verify_episodes.py' '" + dump + "'");
    EXPECT_EQ(verify.rc, 0) << verify.output;
    EXPECT_NE(verify.output.find("60 episodes"), std::string::npos) << verify.output;  // 2 x 30
  }
  EXPECT_TRUE(fs::exists(out + "/merged/report.md"));
  EXPECT_TRUE(fs::exists(out + "/merged/figures/curve_empty.png"));
}

TEST(Sweep, TheLongListingIsOneShellCommandPerJob) {
  BenchScratch s("sweep-long");
  const std::string sweep = s.write("s.yaml", "command: train\nconfigs: {empty: " + kSrc +
                                                  "/configs/paper/empty.yaml}\n"
                                                  "variants: {odd: [\"policy.name=it's x y\"]}\n");
  const auto r = runQplan("sweep '" + sweep + "' --list --long");
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto tab = r.output.find('\t');
  ASSERT_NE(tab, std::string::npos) << r.output;
  // The shell reads the quoted word back as the override it was.
  std::string command = r.output.substr(tab + 1);
  command.erase(command.find_last_not_of('\n') + 1);
  const std::string words =
      "set -- " + command.substr(command.find(' ') + 1) + "; for w; do printf '%s\\n' \"$w\"; done";
  const std::string out =
      runCommand("sh -c \"$(cat <<'QPLAN_EOF'\n" + words + "\nQPLAN_EOF\n)\"").output;
  EXPECT_NE(out.find("\npolicy.name=it's x y\n"), std::string::npos) << out;
}
