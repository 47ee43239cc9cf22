// `qplan sweep` within bounds (issue #20): the job count is checked from the
// axis sizes before any job is made, --job and --shard select without the
// whole list, ids and folder names fit a file name, every name follows the
// one name rule before anything is written, and the ids of every existing
// sweep are unchanged.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "bench_scratch.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/sweep_file.hpp"
#include "sweep_test_support.hpp"

namespace fs = std::filesystem;
using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

std::string configError(const std::string& path) {
  try {
    qplan::runtime::readSweepGrid(path);
  } catch (const qplan::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string seedList(int n) {
  std::string list = "[";
  for (int i = 0; i < n; ++i) list += (i ? ", " : "") + std::to_string(i);
  return list + "]";
}

/// Runs `qplan ARGS` under an address-space limit far below what an
/// expanded grid of these sizes took (2-8 GB), where the build allows it.
CommandResult runLimited(const std::string& args) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return runQplan(args);  // sanitizers reserve terabytes of address space
#else
  return runCommand("prlimit --as=1500000000 '" + std::string(QPLAN_BINARY) + "' " + args);
#endif
}

}  // namespace

TEST(SweepBounds, AGridOverTheMaximumIsAConfigErrorNamingItsKeysBeforeAnyJobIsMade) {
  BenchScratch s("sweep-bound");
  s.write("bench.yaml", "");  // --list reads no config, only checks that it is a file
  // Five lines, 10^8 jobs: it took 44 s and 2.2 GB to fail with a raw exception.
  const std::string huge = s.write("huge.yaml",
                                   "command: bench\n"
                                   "configs: {b: bench.yaml}\n"
                                   "seeds: " +
                                       seedList(1000) +
                                       "\n"
                                       "shards: 100000\n");
  const std::string out = s.dir.string() + "/out";
  for (const std::string args :
       {"--list", "--job bench-b-s0-shard0of100000-00000000", "--shard 0/7"}) {
    const auto r = runLimited("sweep '" + huge + "' --out '" + out + "' " + args);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find("huge.yaml:4"), std::string::npos) << r.output;  // the largest axis
    EXPECT_NE(r.output.find("shards: the grid has 100000000 jobs (configs 1 x seeds 1000 x "
                            "shards 100000), over the maximum of 50000"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("max_jobs"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // 10^6 jobs from two axes: the same, naming both.
  std::string variants = "variants:\n";
  for (int i = 0; i < 1000; ++i) variants += "  v" + std::to_string(i) + ": []\n";
  const std::string million =
      s.write("million.yaml", "command: train\nconfigs: {e: bench.yaml}\nseeds: " + seedList(1000) +
                                  "\n" + variants);
  const auto r =
      runLimited("sweep '" + million + "' --out '" + out + "' --job train-e-v0-s0-00000000");
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("1000000 jobs (configs 1 x variants 1000 x seeds 1000)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));

  // max_jobs raises (or lowers) the maximum, within its own bound.
  const std::string small =
      "command: train\nconfigs: {e: bench.yaml}\nseeds: " + seedList(150) + "\n";
  EXPECT_NE(configError(s.write("a.yaml", small + "max_jobs: 100\n"))
                .find("seeds: the grid has 150 jobs (configs 1 x seeds 150), over the maximum of "
                      "100"),
            std::string::npos);
  EXPECT_EQ(qplan::runtime::readSweepGrid(s.write("b.yaml", small + "max_jobs: 150\n")).size(),
            150u);
  const std::string too_high = configError(s.write("c.yaml", small + "max_jobs: 100001\n"));
  EXPECT_NE(too_high.find("c.yaml:4"), std::string::npos) << too_high;
  EXPECT_NE(too_high.find("max_jobs"), std::string::npos) << too_high;
}

TEST(SweepBounds, JobAndShardPickJobsOfALargeGridWithoutListingIt) {
  BenchScratch s("sweep-pick");
  s.write("c.yaml", "");
  std::string variants = "variants:\n";
  for (int i = 0; i < 20; ++i)
    variants += "  v" + std::to_string(i) + ": [x=" + std::to_string(i) + "]\n";
  // 20 x 1000 = 20,000 jobs (a --job of such a grown sweep took 21-23 s).
  const std::string sweep = s.write(
      "s.yaml", "command: train\nconfigs: {c: c.yaml}\nseeds: " + seedList(1000) + "\n" + variants);
  const auto grid = qplan::runtime::readSweepGrid(sweep);
  ASSERT_EQ(grid.size(), 20000u);
  const auto all = runLimited("sweep '" + sweep + "' --list");
  ASSERT_EQ(all.rc, 0) << all.output.substr(0, 2000);
  const auto ids = lines(all.output);
  ASSERT_EQ(ids.size(), 20000u);
  // The lazy grid makes the same jobs as the full expansion, in --list order.
  const auto full = qplan::runtime::readSweepFile(sweep);
  for (std::size_t i = 0; i < ids.size(); i += 997) {
    EXPECT_EQ(full.jobs[i].id, ids[i]);
    EXPECT_EQ(grid.job(i).id, ids[i]);
    EXPECT_EQ(grid.idPrefix(i) + ids[i].substr(ids[i].size() - 9), ids[i]);
  }
  EXPECT_EQ(ids[1001].rfind("train-c-v1-s1-", 0), 0u) << ids[1001];
  const auto picked =
      runLimited("sweep '" + sweep + "' --list --job " + ids[19999] + " --job " + ids[3]);
  ASSERT_EQ(picked.rc, 0) << picked.output;
  EXPECT_EQ(lines(picked.output), (std::vector<std::string>{ids[3], ids[19999]}));  // list order
  const auto shard = runLimited("sweep '" + sweep + "' --list --shard 6665/6667");
  ASSERT_EQ(shard.rc, 0) << shard.output;
  EXPECT_EQ(lines(shard.output),
            (std::vector<std::string>{ids[6665], ids[6665 + 6667], ids[19999]}));
  // An id with a known prefix and another hash is no job.
  std::string wrong = ids[5];
  wrong.back() = wrong.back() == '0' ? '1' : '0';
  const auto unknown = runQplan("sweep '" + sweep + "' --list --job " + wrong);
  EXPECT_EQ(unknown.rc, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--job " + wrong + ": no job of that id"), std::string::npos)
      << unknown.output;
}

TEST(SweepBounds, TheRecordIsWrittenOneJobAtATimeAsBefore) {
  BenchScratch s("sweep-record");
  s.write("a.yaml", "");
  s.write("b.yaml", "");
  const std::string sweep = s.write("s.yaml",
                                    "command: bench\n"
                                    "configs: {a: a.yaml, b: b.yaml}\n"
                                    "variants: {base: [], odd: [\"x=it's \\\"q\\\"\"]}\n"
                                    "task_sets: [t1, t2]\n"
                                    "planners: [P]\n"
                                    "seeds: [3, 4]\n"
                                    "shards: 3\n");
  const auto grid = qplan::runtime::readSweepGrid(sweep);
  EXPECT_EQ(grid.size(), 2u * 2 * 2 * 1 * 2 * 3);
  EXPECT_EQ(qplan::runtime::sweepRecordText(grid),
            qplan::runtime::sweepRecord(qplan::runtime::readSweepFile(sweep)).dump(2) + "\n");
}

TEST(SweepBounds, TheIdsOfEverySweepOfRecordAreUnchanged) {
  // docs/results/sweeps/<name>/sweep.json holds the ids the sweep of record
  // ran with (configs/sweeps/<name>.yaml).
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kSrc + "/docs/results/sweeps")) {
    const fs::path record = entry.path() / "sweep.json";
    const std::string file = kSrc + "/configs/sweeps/" + entry.path().filename().string() + ".yaml";
    if (!fs::exists(record) || !fs::exists(file)) continue;
    std::vector<std::string> recorded;
    const auto jobs = readJson(record.string())["jobs"];
    for (const auto& j : jobs) recorded.push_back(j["id"].get<std::string>());
    std::vector<std::string> now;
    for (const auto& j : qplan::runtime::readSweepFile(file).jobs) now.push_back(j.id);
    EXPECT_EQ(now, recorded) << file;
    ++checked;
  }
  EXPECT_GE(checked, 3);
  // Other shapes, with the ids the code before issue #20 gave them (the
  // configs are relative, so the ids do not depend on the checkout).
  BenchScratch s("sweep-golden");
  fs::create_directories(s.dir / "sub");
  for (const char* f : {"bench.yaml", "curriculum.yaml", "sub/empty.yaml"}) s.write(f, "");
  const auto ids = [&](const std::string& name, const std::string& text) {
    std::vector<std::string> out;
    for (const auto& j : qplan::runtime::readSweepFile(s.write(name, text)).jobs)
      out.push_back(j.id);
    return out;
  };
  EXPECT_EQ(
      ids("g1.yaml",
          "command: bench\nconfigs: {bench: bench.yaml}\nvariants: {base: [], fast: "
          "[seed=3]}\ntask_sets: [room-32-32-4]\nplanners: [GridAStar, RRTConnect]\nseeds: "
          "[7]\nshards: 2\n"),
      (std::vector<std::string>{"bench-bench-base-s7-room-32-32-4-GridAStar-shard0of2-dd59cf82",
                                "bench-bench-base-s7-room-32-32-4-GridAStar-shard1of2-0f8377ed",
                                "bench-bench-base-s7-room-32-32-4-RRTConnect-shard0of2-dd976777",
                                "bench-bench-base-s7-room-32-32-4-RRTConnect-shard1of2-3da78b18",
                                "bench-bench-fast-s7-room-32-32-4-GridAStar-shard0of2-951c2c88",
                                "bench-bench-fast-s7-room-32-32-4-GridAStar-shard1of2-492eb301",
                                "bench-bench-fast-s7-room-32-32-4-RRTConnect-shard0of2-9827f387",
                                "bench-bench-fast-s7-room-32-32-4-RRTConnect-shard1of2-5012a095"}));
  EXPECT_EQ(ids("g2.yaml",
                "command: curriculum\nconfigs: [curriculum.yaml, sub/empty.yaml]\nalgorithms: "
                "[double_q_tabular, double_bp_q]\nset: [training.episodes=40]\nseeds: [0, "
                "16777215]\n"),
            (std::vector<std::string>{"curriculum-curriculum-s0-double_q_tabular-4903aa88",
                                      "curriculum-curriculum-s16777215-double_q_tabular-71dbaf8e",
                                      "curriculum-curriculum-s0-double_bp_q-55822999",
                                      "curriculum-curriculum-s16777215-double_bp_q-51ea990a",
                                      "curriculum-sub-empty-s0-double_q_tabular-5df25ab3",
                                      "curriculum-sub-empty-s16777215-double_q_tabular-7e148b9b",
                                      "curriculum-sub-empty-s0-double_bp_q-41dfc770",
                                      "curriculum-sub-empty-s16777215-double_bp_q-7730aa1c"}));
  // 179 characters: within the bound, unchanged.
  const std::string label(100, 'L'), variant(60, 'V');
  EXPECT_EQ(ids("g3.yaml", "command: train\nconfigs: {" + label + ": sub/empty.yaml}\nvariants: {" +
                               variant + ": [policy.lr=0.002]}\nseeds: [1]\n"),
            (std::vector<std::string>{"train-" + label + "-" + variant + "-s1-e9073f79"}));
}

TEST(SweepBounds, IdsAndGridPointsFitAFileNameAndStayDistinct) {
  BenchScratch s("sweep-long-ids");
  s.write("c.yaml", "");
  const std::string label(100, 'L'), v1(100, 'V'), v2 = std::string(99, 'V') + "W";
  const auto sweep = qplan::runtime::readSweepFile(
      s.write("s.yaml", "command: bench\nconfigs: {" + label + ": c.yaml}\nvariants: {" + v1 +
                            ": [], " + v2 + ": []}\ntask_sets: [" + std::string(100, 'T') +
                            "]\nplanners: [" + std::string(100, 'P') + "]\nshards: 2\n"));
  ASSERT_EQ(sweep.jobs.size(), 4u);
  std::set<std::string> ids, points;
  for (const auto& j : sweep.jobs) {
    EXPECT_LE(j.id.size(), qplan::runtime::kMaxJobIdLength) << j.id;
    EXPECT_LE(j.gridPoint().size(), qplan::runtime::kMaxJobIdLength) << j.gridPoint();
    EXPECT_EQ(j.id.rfind("bench-" + label + "-VVVV", 0), 0u) << j.id;  // readable, then cut
    ids.insert(j.id);
    points.insert(j.gridPoint());
  }
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_EQ(points.size(), 2u);  // the two shards of a point share it; the variants do not
  // And they run: the folder names are accepted by the file system.
  const std::string out = s.dir.string() + "/out";
  const auto listed = runQplan("sweep '" + s.dir.string() + "/s.yaml' --list --long");
  EXPECT_EQ(listed.rc, 0) << listed.output;
  for (const auto& id : ids) fs::create_directories(fs::path(out) / "jobs" / id);
}

TEST(SweepBounds, NamesThatCannotBeFileNamesAreConfigErrorsBeforeAnythingIsWritten) {
  BenchScratch s("sweep-names");
  s.write("c.yaml", "");
  const std::string out = s.dir.string() + "/out";
  const std::string long_name(300, 'n');
  struct Case {
    std::string file, text, where, key;
  };
  const std::vector<Case> cases{
      {"label.yaml", "command: train\nconfigs:\n  " + long_name + ": c.yaml\n", "label.yaml:3",
       "a config label (it is part of job ids): 300 characters, over the 100 allowed"},
      {"variant.yaml", "command: train\nconfigs: {c: c.yaml}\nvariants:\n  " + long_name + ": []\n",
       "variant.yaml:4", "a variant name (it is part of job ids): 300 characters"},
      {"algorithm.yaml", "command: curriculum\nconfigs: {c: c.yaml}\nalgorithms: [../x]\n",
       "algorithm.yaml:3", "algorithms: an algorithm: '../x' holds '/'"},
      {"taskset.yaml", "command: bench\nconfigs: {c: c.yaml}\ntask_sets: [../../../x]\n",
       "taskset.yaml:3", "task_sets: a task set: '../../../x' holds '/'"},
      {"planner.yaml", "command: bench\nconfigs: {c: c.yaml}\nplanners: ['a,b']\n",
       "planner.yaml:3", "planners: a planner: 'a,b' holds ','"},
      {"name.yaml", "name: ..\ncommand: train\nconfigs: {c: c.yaml}\n", "name.yaml:1",
       "name: the sweep name: '..' names a folder"},
      {"bad stem.yaml", "command: train\nconfigs: {c: c.yaml}\n", "bad stem.yaml",
       "the sweep name (the file's stem): 'bad stem' holds a space"},
  };
  for (const auto& c : cases) {
    const std::string path = s.write(c.file, c.text);
    for (const std::string args : {"", " --list"}) {
      const auto r = runQplan("sweep '" + path + "' --out '" + out + "'" + args);
      EXPECT_EQ(r.rc, 2) << c.file << ": " << r.output;
      EXPECT_NE(r.output.find(c.where), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(c.key), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(out)) << c.file << ": " << r.output;
    }
  }
  // A '+' is allowed by the rule; the id maps it to '_' as before.
  const auto plus = qplan::runtime::readSweepFile(
      s.write("plus.yaml", "command: train\nconfigs: {a+b: c.yaml}\nseeds: [1]\n"));
  EXPECT_EQ(plus.jobs.at(0).id.rfind("train-a_b-s1-", 0), 0u) << plus.jobs.at(0).id;
}

TEST(SweepBounds, ARecordOfTheSameGridIsNotMadeAgainButAnEditedRecordIsCheckedAgain) {
  // OUT/sweep.digest names the grid sweep.json was written for and the
  // file's size and time: a later --job of that grid makes no other job,
  // and a sweep.json changed since is compared job by job again.
  BenchScratch s("sweep-digest");
  s.write("c.yaml", "");
  const std::string sweep =
      s.write("s.yaml", "command: train\nconfigs: {c: c.yaml}\nseeds: " + seedList(50) + "\n");
  const std::string out = s.dir.string() + "/out";
  const auto ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  ASSERT_EQ(ids.size(), 50u);
  runQplan("sweep '" + sweep + "' --out '" + out + "' --job " + ids[0]);
  const std::string record = readText(out + "/sweep.json");
  EXPECT_EQ(record,
            qplan::runtime::sweepRecordText(qplan::runtime::readSweepGrid(sweep)));  // as before
  ASSERT_TRUE(fs::exists(out + "/sweep.digest"));
  const std::string digest = readText(out + "/sweep.digest");
  EXPECT_EQ(digest.rfind(qplan::runtime::readSweepGrid(sweep).digest() + " ", 0), 0u) << digest;
  runQplan("sweep '" + sweep + "' --out '" + out + "' --job " + ids[1]);
  EXPECT_EQ(readText(out + "/sweep.json"), record);
  EXPECT_EQ(readText(out + "/sweep.digest"), digest);
  // An edited record (a job's override changed): no longer this grid's.
  std::string edited = record;
  const std::size_t at = edited.find("\"overrides\": []");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 15, "\"overrides\": [\"x=1\"]");
  std::ofstream(out + "/sweep.json") << edited;
  const auto refused = runQplan("sweep '" + sweep + "' --out '" + out + "' --job " + ids[2]);
  EXPECT_EQ(refused.rc, 2) << refused.output;
  EXPECT_NE(refused.output.find("this folder holds another sweep"), std::string::npos)
      << refused.output;
  // The record as written is this grid's again.
  std::ofstream(out + "/sweep.json") << record;
  const auto again = runQplan("sweep '" + sweep + "' --out '" + out + "' --job " + ids[2]);
  EXPECT_EQ(again.output.find("another sweep"), std::string::npos) << again.output;
}
