// `qplan bench` checks every MovingAI scenario row against its map (issue
// #10): a wrong row stops the bench with exit 4 naming the file, the line and
// both lengths, before anything is written; `scenario_check: warn` prints one
// line per bad row and leaves it out (docs/reliability.md, "Inputs").
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "bench_scratch.hpp"
#include "qplan/bench/bench_config.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kMaps = std::string(QPLAN_SOURCE_DIR) + "/tests/data/real_maps/movingai/";

/// A scratch folder of this test file.
struct Scratch : qplan_test::BenchScratch {
  Scratch() : BenchScratch("scen") {}
};

/// The first `rows` rows of the committed empty-16-16 scenario, then `extra`.
std::string scenarioWith(const std::string& extra, int rows = 3) {
  std::ifstream in(kMaps + "empty-16-16-random-1.scen");
  std::string text, line;
  for (int i = 0; i <= rows && std::getline(in, line); ++i) text += line + "\n";
  return text + extra;
}

std::string benchConfig(const std::string& map, const std::string& scen,
                        const std::string& extra = "") {
  return "task_sets:\n  open:\n    map: " + map + "\n    scenario: " + scen + "\n" + extra +
         "planners:\n  GridAStar: {type: grid_astar}\n";
}

struct BenchRun {
  int code;
  std::string err;
};

BenchRun runBench(const Scratch& s, const std::string& config) {
  const std::string err = (s.dir / "stderr.txt").string();
  const int rc =
      std::system(("'" + std::string(QPLAN_BINARY) + "' bench '" + config + "' --out '" +
                   (s.dir / "out").string() + "' --quiet >/dev/null 2>'" + err + "' </dev/null")
                      .c_str());
  std::ifstream in(err);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1,
          std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>())};
}

// A row with a wrong optimal length (the "11.3" ratio of the issue): exit 4,
// the file, the line, both lengths, and no output folder.
TEST(BenchScenarioCheck, AWrongRowStopsTheBenchWithTheRowAndBothLengths) {
  Scratch s;
  const std::string scen =
      s.write("bad.scen", scenarioWith("1\tempty-16-16.map\t16\t16\t8\t13\t7\t8\t0.5\n"));
  const BenchRun r =
      runBench(s, s.write("bench.yaml", benchConfig(kMaps + "empty-16-16.map", scen)));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find(scen + ":5: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.50000000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5.41421356"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.dir / "out"));
}

TEST(BenchScenarioCheck, WarnPrintsOneLinePerBadRowAndDropsIt) {
  Scratch s;
  std::string bad;
  for (int i = 0; i < 25; ++i) bad += "1\tempty-16-16.map\t16\t16\t8\t13\t7\t8\t6\n";
  const std::string scen = s.write("bad.scen", scenarioWith(bad));
  const std::string config = s.write(
      "bench.yaml", benchConfig(kMaps + "empty-16-16.map", scen, "    scenario_check: warn\n"));
  const qplan::bench::BenchConfig c = qplan::bench::readBenchConfig(config, {});
  ASSERT_EQ(c.task_sets.size(), 1u);
  EXPECT_EQ(c.task_sets[0].tasks.size(), 3u);  // the three good rows
  const BenchRun r = runBench(s, config);
  EXPECT_EQ(r.code, 0) << r.err;
  int lines = 0;
  for (std::size_t at = r.err.find("(row skipped)"); at != std::string::npos;
       at = r.err.find("(row skipped)", at + 1))
    ++lines;
  EXPECT_EQ(lines, 20) << r.err;  // bounded
  EXPECT_NE(r.err.find(scen + ":5: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5 more rows skipped"), std::string::npos) << r.err;
  // A bad value of the key itself is a config error.
  const BenchRun key = runBench(
      s, s.write("bench2.yaml",
                 benchConfig(kMaps + "empty-16-16.map", scen, "    scenario_check: ignore\n")));
  EXPECT_EQ(key.code, 2) << key.err;
  EXPECT_NE(key.err.find("scenario_check"), std::string::npos) << key.err;
}

// Special files as the bench's map or scenario: exit 4 at once, with the path.
TEST(BenchScenarioCheck, SpecialFilesAsMapOrScenarioAreRefused) {
  Scratch s;
  const std::string fifo = (s.dir / "in.fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string good_scen = kMaps + "empty-16-16-random-1.scen";
  for (const auto& [map, scen] : {std::pair<std::string, std::string>{fifo, good_scen},
                                  {"/dev/zero", good_scen},
                                  {kMaps + "empty-16-16.map", fifo},
                                  {kMaps + "empty-16-16.map", "/dev/zero"}}) {
    const std::string bad = map == fifo || map == "/dev/zero" ? map : scen;
    SCOPED_TRACE(bad);
    const BenchRun r = runBench(s, s.write("bench.yaml", benchConfig(map, scen)));
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find(bad + ": not a regular file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(s.dir / "out"));
  }
}

}  // namespace
