// `qplan bench --shard i/N` + `qplan merge` (issue #13 §2): the merged shards
// of a bench are the single-process run -- the same results.csv rows and
// path dump (timings aside), one OMPL log per task set with the same runs,
// one Planner Arena database with the same run count, the same summary
// figures -- for deterministic planners (grid A*, a learned policy).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "bench_scratch.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "sweep_test_support.hpp"

namespace fs = std::filesystem;
using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

std::string benchConfig() {
  const std::string stage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  const std::string maps = kSrc + "/tests/data/real_maps/movingai/";
  return "seed: 0\n"
         "robot_radius: 0.25\n"
         "time_limit: 0.5\n"
         "task_sets:\n"
         "  dense: {environment: " +
         kSrc +
         "/configs/qplan/dense.yaml, tasks: 5}\n"
         "  room: {map: " +
         maps + "room-32-32-4.map, scenario: " + maps +
         "room-32-32-4-random-1.scen, rows: 6}\n"
         "planners:\n"
         "  GridAStar: {type: grid_astar}\n"
         "  BPQ: {type: policy, config: " +
         stage + "config.yaml, weights: " + stage + "weights.qpw}\n";
}

/// results.csv without its timing columns (time_s, global_planning_time_s,
/// execution_time_s).
std::vector<std::string> rowsWithoutTimes(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(readText(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i != 11 && i != 20 && i != 21) kept += cells[i] + ",";
    out.push_back(kept);
  }
  return out;
}

std::vector<std::string> dumpLines(const std::string& path) {
  qplan::runtime::DumpLineReader reader(path);
  std::vector<std::string> out;
  for (std::string line; reader.next(line);) out.push_back(line);
  return out;
}

/// summary.json's figures without the timing ones.
nlohmann::json figures(nlohmann::json summary) {
  nlohmann::json out = summary["task_sets"];
  for (auto& [set, js] : out.items())
    for (auto& [planner, jp] : js["planners"].items()) {
      jp.erase("median_time_ms");
      jp.erase("p95_time_ms");
      jp.erase("global_planning_time_share");
    }
  return out;
}

long runCount(const std::string& log) {
  // OMPL's log: "<n> runs" after each planner's properties.
  std::istringstream in(readText(log));
  long total = 0;
  for (std::string line; std::getline(in, line);)
    if (line.size() > 5 && line.compare(line.size() - 5, 5, " runs") == 0)
      total += std::stol(line.substr(0, line.find(' ')));
  return total;
}

struct ShardedBench {
  BenchScratch scratch{"bench-shards"};
  std::string config, single, sweep_dir;
  explicit ShardedBench(int shards) {
    config = scratch.write("bench.yaml", benchConfig());
    single = scratch.dir.string() + "/single";
    sweep_dir = scratch.dir.string() + "/sweep";
    scratch.write("sweep.yaml", "command: bench\nconfigs: {small: bench.yaml}\nshards: " +
                                    std::to_string(shards) + "\n");
  }
  std::string sweepFile() const { return (scratch.dir / "sweep.yaml").string(); }
};

}  // namespace

TEST(BenchShards, FourMergedShardsAreTheSingleProcessRun) {
  ShardedBench b(4);
  const auto single = runQplan("bench '" + b.config + "' --out '" + b.single + "' --quiet");
  ASSERT_EQ(single.rc, 0) << single.output;
  EXPECT_EQ(readJson(b.single + "/run.json")["state"], "complete");
  const auto sweep = runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "'");
  ASSERT_EQ(sweep.rc, 0) << sweep.output;
  const auto merge = runQplan("merge '" + b.sweep_dir + "'");
  ASSERT_EQ(merge.rc, 0) << merge.output;
  const std::string merged = b.sweep_dir + "/merged/bench/small";
  // Run again: every shard is complete (its whole config hashed the same).
  const auto again = runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "'");
  ASSERT_EQ(again.rc, 0) << again.output;
  EXPECT_NE(again.output.find("4 of 4 selected jobs complete"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("running"), std::string::npos) << again.output;

  EXPECT_EQ(rowsWithoutTimes(merged + "/results.csv"), rowsWithoutTimes(b.single + "/results.csv"));
  EXPECT_EQ(rowsWithoutTimes(merged + "/results.csv").size(), 1u + 11 * 2);
  EXPECT_EQ(dumpLines(merged + "/paths.jsonl.gz"), dumpLines(b.single + "/paths.jsonl.gz"));
  EXPECT_EQ(figures(readJson(merged + "/summary.json")),
            figures(readJson(b.single + "/summary.json")));
  for (const char* set : {"dense", "room"})
    EXPECT_EQ(runCount(merged + "/" + set + ".log"), runCount(b.single + "/" + set + ".log"))
        << set;
  EXPECT_EQ(runCount(merged + "/dense.log"), 5 * 2);
  EXPECT_TRUE(fs::exists(merged + "/bench.db"));
  EXPECT_NE(merge.output.find("22 run rows (expected 22)"), std::string::npos) << merge.output;
  // The merged path dump replays with the independent verifier.
  const auto verify = runCommand(std::string(QPLAN_SYSTEM_PYTHON) + " '" + kSrc +
                                 "/scripts/verify_bench_paths.py' '" + merged + "/paths.jsonl.gz'");
  EXPECT_EQ(verify.rc, 0) << verify.output;
  EXPECT_NE(verify.output.find("claimed successes replay"), std::string::npos) << verify.output;
  // Each shard is an ordinary bench folder of its part, with its manifest.
  const auto shard0 = readJson(b.sweep_dir + "/sweep.json")["jobs"][0]["id"].get<std::string>();
  const auto manifest = readJson(b.sweep_dir + "/jobs/" + shard0 + "/run.json");
  EXPECT_EQ(manifest["kind"], "bench");
  EXPECT_EQ(manifest["state"], "complete");
  EXPECT_EQ(manifest["shard"], (nlohmann::json{{"index", 0}, {"count", 4}}));
  // Tasks 0, 4, 8 of the 11 (5 dense, then 6 room): dense 0 and 4, room 3.
  const auto rows = rowsWithoutTimes(b.sweep_dir + "/jobs/" + shard0 + "/results.csv");
  ASSERT_EQ(rows.size(), 1u + 3 * 2);
  EXPECT_EQ(rows[1].rfind("dense,0,", 0), 0u);
  EXPECT_EQ(rows[3].rfind("dense,4,", 0), 0u);
  EXPECT_EQ(rows[5].rfind("room,3,", 0), 0u);

  // The build the shards ran is the merged summary's; shards of different
  // builds keep each one's (docs/reliability.md, "What a run records").
  const nlohmann::json build = readJson(b.single + "/summary.json")["build"];
  ASSERT_TRUE(build.contains("git_commit")) << build.dump();
  EXPECT_EQ(readJson(merged + "/summary.json")["build"], build);
  EXPECT_EQ(manifest["build"]["git_commit"], build["git_commit"]);
  const std::string shard_summary = b.sweep_dir + "/jobs/" + shard0 + "/summary.json";
  nlohmann::json edited = readJson(shard_summary);
  edited["build"]["compiler"] = "another compiler";
  std::ofstream(shard_summary) << edited.dump(2);
  fs::remove_all(b.sweep_dir + "/merged");
  const auto remerge = runQplan("merge '" + b.sweep_dir + "'");
  ASSERT_EQ(remerge.rc, 0) << remerge.output;
  const nlohmann::json shards = readJson(merged + "/summary.json")["build"]["shards"];
  ASSERT_EQ(shards.size(), 4u) << shards.dump();
  EXPECT_EQ(shards[0]["compiler"], "another compiler");
  EXPECT_EQ(shards[1], build);
}

TEST(BenchShards, MoreShardsThanTasksAndADamagedShard) {
  ShardedBench b(13);  // 11 tasks: shards 11 and 12 hold none
  ASSERT_EQ(runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "'").rc, 0);
  const auto merge = runQplan("merge '" + b.sweep_dir + "'");
  ASSERT_EQ(merge.rc, 0) << merge.output;
  EXPECT_EQ(rowsWithoutTimes(b.sweep_dir + "/merged/bench/small/results.csv").size(), 1u + 22);
  // A shard that lost its last row: the merge names the file, writes nothing.
  const auto shard3 = readJson(b.sweep_dir + "/sweep.json")["jobs"][3]["id"].get<std::string>();
  const std::string csv = b.sweep_dir + "/jobs/" + shard3 + "/results.csv";
  std::string text = readText(csv);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  std::ofstream(csv) << text;
  fs::remove_all(b.sweep_dir + "/merged");
  const auto damaged = runQplan("merge '" + b.sweep_dir + "'");
  EXPECT_EQ(damaged.rc, 4) << damaged.output;
  EXPECT_NE(damaged.output.find(csv), std::string::npos) << damaged.output;
  EXPECT_NE(damaged.output.find("incomplete shard"), std::string::npos) << damaged.output;
  EXPECT_FALSE(fs::exists(b.sweep_dir + "/merged"));
  EXPECT_FALSE(fs::exists(b.sweep_dir + "/merged.partial"));
}

TEST(BenchShards, AnEditedInputIsAnotherRunAndShardsOfTwoInputsAreNotMixed) {
  ShardedBench b(2);
  // The bench reads a scenario copied into the scratch folder.
  const std::string maps = kSrc + "/tests/data/real_maps/movingai/";
  const std::string scen = (b.scratch.dir / "room.scen").string();
  fs::copy_file(maps + "room-32-32-4-random-1.scen", scen);
  std::string config = readText(b.config);
  const std::string old_scen = maps + "room-32-32-4-random-1.scen";
  config.replace(config.find(old_scen), old_scen.size(), scen);
  b.scratch.write("bench.yaml", config);
  ASSERT_EQ(runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "'").rc, 0);
  // The bench file stays as it is; the scenario behind it loses a row.
  std::string rows = readText(scen);
  const auto second = rows.find('\n', rows.find('\n') + 1);
  rows.erase(rows.find('\n') + 1, second - rows.find('\n'));
  std::ofstream(scen) << rows;
  const auto edited = runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "'");
  EXPECT_EQ(edited.rc, 1) << edited.output;
  EXPECT_NE(edited.output.find("config file changed"), std::string::npos) << edited.output;
  // Shard 0 redone with the new scenario, shard 1 left as it was: the
  // merge refuses to mix them, and writes nothing.
  const auto jobs = readJson(b.sweep_dir + "/sweep.json")["jobs"];
  const std::string shard0 = jobs[0]["id"].get<std::string>();
  fs::remove_all(b.sweep_dir + "/jobs/" + shard0);
  ASSERT_EQ(
      runQplan("sweep '" + b.sweepFile() + "' --out '" + b.sweep_dir + "' --job " + shard0).rc, 0);
  const auto mixed = runQplan("merge '" + b.sweep_dir + "'");
  EXPECT_EQ(mixed.rc, 4) << mixed.output;
  EXPECT_NE(mixed.output.find("inputs_hash"), std::string::npos) << mixed.output;
  EXPECT_FALSE(fs::exists(b.sweep_dir + "/merged"));
  EXPECT_FALSE(fs::exists(b.sweep_dir + "/merged.partial"));
}

TEST(BenchShards, BadSelectionsAreConfigErrors) {
  ShardedBench b(2);
  const auto run = [&](const std::string& args) {
    return runQplan("bench '" + b.config + "' --out '" + b.single + "' --quiet " + args);
  };
  for (const char* bad : {"2/2", "x", "1/", "0/0"}) {
    const auto r = run(std::string("--shard ") + bad);
    EXPECT_EQ(r.rc, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
  }
  const auto set = run("--task-set nowhere");
  EXPECT_EQ(set.rc, 2) << set.output;
  EXPECT_NE(set.output.find("the task sets are: dense, room"), std::string::npos) << set.output;
  const auto planner = run("--planner Nope");
  EXPECT_EQ(planner.rc, 2) << planner.output;
  EXPECT_NE(planner.output.find("the planners are: GridAStar, BPQ"), std::string::npos)
      << planner.output;
  const auto one = run("--task-set room --planner GridAStar");
  ASSERT_EQ(one.rc, 0) << one.output;
  EXPECT_EQ(rowsWithoutTimes(b.single + "/results.csv").size(), 1u + 6);
  // Never into another kind of run's folder.
  const std::string train_dir = b.scratch.dir.string() + "/train";
  fs::create_directories(train_dir);
  std::ofstream(train_dir + "/run.json") << R"({"kind": "train", "state": "complete"})";
  const auto over = runQplan("bench '" + b.config + "' --out '" + train_dir + "' --quiet");
  EXPECT_EQ(over.rc, 2) << over.output;
  EXPECT_NE(over.output.find("holds a qplan train run"), std::string::npos) << over.output;
}
