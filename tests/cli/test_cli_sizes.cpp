// Issue #10: sizes inside the documented ranges that cannot be satisfied —
// memory that does not exist, obstacle densities the generator cannot
// place — are config errors at configure time, naming the key, before
// anything is written under --out.
#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;
namespace fs = std::filesystem;

bool nothingUnder(const std::string& out) {
  return !fs::exists(out) || fs::is_empty(out);
}

TEST_F(Cli, ANetworkLargerThanMemoryIsAConfigErrorNamingHidden) {
  std::string hidden = "policy.hidden=[4096";
  for (int i = 1; i < 64; ++i) hidden += ",4096";
  hidden += "]";
  const std::string out = dir_.file("huge_network");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--set", hidden});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, "policy.hidden") << describe(r);
  EXPECT_CONTAINS(r.err, "of physical memory") << describe(r);
  EXPECT_NOT_CONTAINS(r.err, "bad_alloc") << describe(r);
  EXPECT_TRUE(nothingUnder(out)) << describe(r);
}

TEST_F(Cli, AReplayCapacityLargerThanMemoryIsAConfigErrorNamingCapacity) {
  // ego_patch observes ~100 features: 1e8 transitions need over 100 GB.
  const std::string yaml =
      replaceLine(withSensor("ego_patch"), "  capacity:", "  capacity: 100000000");
  const std::string config = writeConfig("ego.yaml", yaml);
  for (const char* replay : {"replay_per", "replay_uniform"}) {
    SCOPED_TRACE(replay);
    const std::string out = dir_.file(std::string("huge_replay_") + replay);
    const RunResult r = runQplan({"train", config, "--out", out, "--quiet", "--set",
                                  std::string("replay.plugin=") + replay});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_CONTAINS(r.err, "ego.yaml:" + std::to_string(lineOf(yaml, "  capacity:")))
        << describe(r);
    EXPECT_CONTAINS(r.err, "replay.capacity") << describe(r);
    EXPECT_CONTAINS(r.err, "of physical memory") << describe(r);
    EXPECT_TRUE(nothingUnder(out)) << describe(r);
  }
}

// The last resort: an allocation that fails although the plugin's estimate
// fits (here, because an address-space limit is lower than the physical
// memory) is a config error naming the section, not "plugin error ...
// std::bad_alloc". 1e8 transitions of 5 features need about 11 GB.
TEST_F(Cli, AFailedAllocationInConfigureIsAConfigErrorNamingTheSection) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // AddressSanitizer and ThreadSanitizer reserve terabytes of address space
  // for their shadow memory, so a process under an address-space limit
  // cannot start at all.
  GTEST_SKIP() << "prlimit --as cannot run a sanitizer build";
#endif
  const std::string out = dir_.file("limited");
  const RunResult r =
      runQplan({"train", config_, "--out", out, "--quiet", "--set", "replay.plugin=replay_uniform",
                "--set", "replay.capacity=100000000"},
               "prlimit --as=3000000000");
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, "replay") << describe(r);
  EXPECT_NOT_CONTAINS(r.err, "plugin error") << describe(r);
  EXPECT_TRUE(nothingUnder(out)) << describe(r);
}

TEST_F(Cli, AnObstacleDensityTheGeneratorCannotPlaceNamesTheKeyBeforeWriting) {
  const std::string yaml =
      insertAfter(replaceLine(config_text_, "  generator:", "  generator: dense"),
                  "  generator:", "  obstacle_density: 0.9");
  const std::string config = writeConfig("too_dense.yaml", yaml);
  const std::string out = dir_.file("too_dense");
  const RunResult r = runQplan({"train", config, "--out", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, "too_dense.yaml:" + std::to_string(lineOf(yaml, "  obstacle_density:")))
      << describe(r);
  EXPECT_CONTAINS(r.err, "environment.obstacle_density") << describe(r);
  EXPECT_TRUE(nothingUnder(out)) << describe(r);
}

}  // namespace
