// The build without OMPL (-DQPLAN_WITH_OMPL=OFF; registered only there):
// `qplan sweep` runs a 2-seed training sweep and `qplan merge` joins it, and
// `qplan bench` / `qplan plan` are usage errors naming the option to rebuild
// with.
#include <gtest/gtest.h>

#include <string>

#include "bench_scratch.hpp"
#include "sweep_test_support.hpp"

using namespace qplan_test;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;

TEST(WithoutOmpl, ATwoSeedTrainingSweepRunsAndMerges) {
  BenchScratch s("no-ompl-sweep");
  const std::string sweep =
      s.write("s.yaml", "command: train\nconfigs: {empty: " + kSrc +
                            "/configs/paper/empty.yaml}\nseeds: [1, 2]\n"
                            "set: [training.episodes=60, training.eval_episodes=20, "
                            "training.test_episodes=50]\n");
  const std::string out = s.dir.string() + "/out";
  const auto ran = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  ASSERT_EQ(ran.rc, 0) << ran.output;
  const auto merged = runQplan("merge '" + out + "'");
  ASSERT_EQ(merged.rc, 0) << merged.output;
  const auto table = readJson(out + "/merged/table.json");
  ASSERT_EQ(table["rows"].size(), 1u) << table.dump(2);
  const auto& row = table["rows"][0];
  EXPECT_EQ(row["n"], 2) << row.dump(2);
  EXPECT_EQ(row["seeds"].size(), 2u) << row.dump(2);
}

TEST(WithoutOmpl, BenchAndPlanAreUsageErrorsNamingTheOption) {
  for (const std::string command : {"bench configs/bench/bench.yaml --out x",
                                    "plan map.map --start 1,1 --goal 2,2 --planner A"}) {
    const auto r = runQplan(command);
    EXPECT_EQ(r.rc, 64) << command << "\n" << r.output;
    const std::string name = command.substr(0, command.find(' '));
    EXPECT_NE(r.output.find("qplan: usage error: " + name +
                            ": this qplan was built without OMPL (-DQPLAN_WITH_OMPL=OFF)"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("rebuild with -DQPLAN_WITH_OMPL=ON"), std::string::npos) << r.output;
  }
}

TEST(WithoutOmpl, ABenchSweepIsRefusedBeforeAnythingIsWritten) {
  BenchScratch s("no-ompl-bench-sweep");
  const std::string sweep =
      s.write("s.yaml", "command: bench\nconfigs: {b: " + std::string(QPLAN_SOURCE_DIR) +
                            "/configs/bench/bench.yaml}\nshards: 2\n");
  const std::string out = s.dir.string() + "/out";
  const auto r = runQplan("sweep '" + sweep + "' --out '" + out + "'");
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find(sweep + ": command: `bench` jobs: this qplan was built without qplan "
                                  "bench (-DQPLAN_WITH_OMPL=OFF)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
