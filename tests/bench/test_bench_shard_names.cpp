// `qplan merge` of a sharded bench sweep trusts no name it reads back
// (issue #20): a sweep.json field or a shard summary's task-set name that is
// not a file name is a data-file error (exit 4), and nothing is written
// outside the sweep. Needs `qplan bench` (a build with OMPL).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "bench_scratch.hpp"
#include "sweep_test_support.hpp"

namespace fs = std::filesystem;
using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

}  // namespace

namespace {

/// A sharded bench sweep of one grid point (2 shards, 3 grid A* tasks), run.
struct ShardedBenchSweep {
  BenchScratch s{"merge-names"};
  std::string sweep, out;
  std::vector<std::string> ids;
  ShardedBenchSweep() {
    const std::string maps = kSrc + "/tests/data/real_maps/movingai/";
    s.write("bench.yaml",
            "seed: 0\nrobot_radius: 0.25\ntime_limit: 0.5\ntask_sets:\n  room: {map: " + maps +
                "room-32-32-4.map, scenario: " + maps +
                "room-32-32-4-random-1.scen, rows: 3}\n"
                "planners:\n  GridAStar: {type: grid_astar}\n");
    sweep = s.write("s.yaml", "command: bench\nconfigs: {small: bench.yaml}\nshards: 2\n");
    out = s.dir.string() + "/bsout";
    const auto run = runQplan("sweep '" + sweep + "' --out '" + out + "'");
    EXPECT_EQ(run.rc, 0) << run.output;
    ids = lines(runQplan("sweep '" + sweep + "' --list").output);
  }
  void writeJson(const std::string& path, const nlohmann::json& j) const {
    std::ofstream(path) << j.dump(2) << "\n";
  }
  /// Nothing named EVIL anywhere in or beside the scratch folder.
  bool evilWritten() const {
    for (const fs::path& d : {s.dir.parent_path(), s.dir, s.dir / "bsout", s.dir / "bsout/merged"})
      if (fs::exists(d / "EVIL")) return true;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(s.dir, ec); it != fs::end(it); ++it)
      if (it->path().filename().string().find("EVIL") != std::string::npos) return true;
    return false;
  }
};

}  // namespace

TEST(BenchShardNames, AMergeRefusesANameOfTheRecordThatIsNotANameAndNothingIsWrittenOutside) {
  ShardedBenchSweep b;
  ASSERT_EQ(b.ids.size(), 2u);
  const std::string record_path = b.out + "/sweep.json";
  const std::string original = readText(record_path);
  for (const char* key : {"config_label", "variant", "task_set", "planner", "algorithm", "id"}) {
    auto record = nlohmann::json::parse(original);
    for (auto& j : record["jobs"]) j[key] = "../../../EVIL";
    b.writeJson(record_path, record);
    const auto merge = runQplan("merge '" + b.out + "'");
    EXPECT_EQ(merge.rc, 4) << key << merge.output;
    EXPECT_NE(merge.output.find(record_path + ": job 0: \"" + std::string(key) +
                                "\": '../../../EVIL' holds '/'; expected 1 to"),
              std::string::npos)
        << merge.output;
    EXPECT_FALSE(b.evilWritten()) << key;
    EXPECT_FALSE(fs::exists(b.out + "/merged")) << key;
  }
  // A valid name that is not the job's: the id is not the one its fields give.
  auto record = nlohmann::json::parse(original);
  record["jobs"][1]["config_label"] = "other";
  b.writeJson(record_path, record);
  const auto renamed = runQplan("merge '" + b.out + "'");
  EXPECT_EQ(renamed.rc, 4) << renamed.output;
  EXPECT_NE(renamed.output.find("job 1: \"id\" '" + b.ids[1] +
                                "' is not the id its fields give (bench-other-shard1of2-<8 hex "
                                "digits>)"),
            std::string::npos)
      << renamed.output;
  // Two jobs of one id.
  record = nlohmann::json::parse(original);
  record["jobs"][1] = record["jobs"][0];
  b.writeJson(record_path, record);
  const auto twice = runQplan("merge '" + b.out + "'");
  EXPECT_EQ(twice.rc, 4) << twice.output;
  EXPECT_NE(twice.output.find(record_path + ": two jobs have the id " + b.ids[0]),
            std::string::npos)
      << twice.output;
  // The record as written merges.
  std::ofstream(record_path) << original;
  const auto merge = runQplan("merge '" + b.out + "'");
  EXPECT_EQ(merge.rc, 0) << merge.output;
}

TEST(BenchShardNames, AMergeRefusesATaskSetNameOfAShardSummaryThatIsNotAName) {
  ShardedBenchSweep b;
  ASSERT_EQ(b.ids.size(), 2u);
  for (const std::string& id : b.ids) {
    const std::string path = b.out + "/jobs/" + id + "/summary.json";
    auto summary = readJson(path);
    summary["task_set_plan"][0]["name"] = "../../../../EVIL";
    b.writeJson(path, summary);
  }
  const auto merge = runQplan("merge '" + b.out + "'");
  EXPECT_EQ(merge.rc, 4) << merge.output;
  EXPECT_NE(merge.output.find(b.out + "/jobs/" + b.ids[0] +
                              "/summary.json: task_set_plan: name: '../../../../EVIL' holds '/'"),
            std::string::npos)
      << merge.output;
  EXPECT_FALSE(b.evilWritten());
  EXPECT_FALSE(fs::exists(b.out + "/merged"));
}
