// Issue #10, bounded and checked inputs: YAML documents that expand without
// bound, complex keys and deep nesting (configs and ROS map yaml), configs
// with 100k keys, special files given to every map loader, and MovingAI
// scenario rows checked against the map (docs/reliability.md, "Inputs").
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/params.hpp"
#include "test_util.hpp"

namespace qplan {
namespace {

using qplan_test::TempDir;
using qplan_test::writeFile;

template <class E, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception type, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

class InputBounds : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_.file(name);
    writeFile(path, text);
    return path;
  }
  TempDir dir_{"qplan_input_bounds"};
};

// "Billion laughs": each level doubles... here each level holds ten aliases
// of the one before, so nine levels would expand to 10^9 values.
std::string aliasBomb() {
  std::string text = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", " : "") + prev;
    text += "]\n";
  }
  return text;
}

TEST_F(InputBounds, AliasExpansionIsBoundedAndNamesTheFile) {
  const std::string path = write("bomb.yaml", aliasBomb());
  const std::string msg = errorOf<ConfigError>([&] { loadConfigFile(path); });
  EXPECT_CONTAINS(msg, path + ":");
  EXPECT_CONTAINS(msg, "expands to more than");
  // Aliases that stay small are still fine.
  const Params ok = parseConfig("defaults: &d {lr: 0.5}\npolicy: *d\nother: *d\n", "aliases.yaml");
  EXPECT_DOUBLE_EQ(ok.child("other").getDouble("lr"), 0.5);
}

TEST_F(InputBounds, ComplexKeysAreConfigErrorsWithFileAndLine) {
  const std::string seq = write("seq_key.yaml", "seed: 1\n? [a, b]\n: 1\n");
  std::string msg = errorOf<ConfigError>([&] { loadConfigFile(seq); });
  EXPECT_CONTAINS(msg, seq + ":2: ");
  EXPECT_CONTAINS(msg, "keys must be plain scalars");
  const std::string map = write("map_key.yaml", "seed: 1\npolicy:\n  {x: 1}: 2\n");
  msg = errorOf<ConfigError>([&] { loadConfigFile(map); });
  EXPECT_CONTAINS(msg, map + ":3: ");
  EXPECT_CONTAINS(msg, "policy: keys must be plain scalars, found a map");
}

TEST_F(InputBounds, DeepNestingNamesFileLineAndTheBound) {
  for (int depth : {kMaxConfigDepth + 5, 10000}) {
    SCOPED_TRACE(depth);
    const std::string path = write(
        "deep.yaml", "seed: 1\nx: " + std::string(depth, '[') + std::string(depth, ']') + "\n");
    const std::string msg = errorOf<ConfigError>([&] { loadConfigFile(path); });
    EXPECT_CONTAINS(msg, path + ":2");
    EXPECT_CONTAINS(msg, "nesting deeper than " + std::to_string(kMaxConfigDepth) + " levels");
    EXPECT_EQ(msg.find("bad file"), std::string::npos) << msg;
  }
  // Within the bound, a closed document parses.
  const int ok_depth = kMaxConfigDepth - 2;
  const Params ok = parseConfig(
      "x: " + std::string(ok_depth, '[') + "1" + std::string(ok_depth, ']') + "\n", "ok.yaml");
  EXPECT_TRUE(ok.has("x"));
}

TEST_F(InputBounds, RosMapYamlNamesDeepNestingAndComplexKeys) {
  const std::string deep = write("deep_ros.yaml", "image: " + std::string(10000, '[') + "\n");
  std::string msg = errorOf<FileFormatError>([&] { maps::loadRosMapYaml(deep); });
  EXPECT_CONTAINS(msg, deep + ":");
  EXPECT_CONTAINS(msg, "levels deep, over the parser's limit");
  const std::string key = write("key_ros.yaml", "? [a, b]\n: 1\n");
  msg = errorOf<FileFormatError>([&] { maps::loadRosMapYaml(key); });
  EXPECT_CONTAINS(msg, key + ":1");
  const std::string bomb = write("bomb_ros.yaml", aliasBomb());
  msg = errorOf<FileFormatError>([&] { maps::loadRosMapYaml(bomb); });
  EXPECT_CONTAINS(msg, bomb + ":");
}

// Issue #10: 100k unknown keys took over a minute (quadratic lookups). Only
// the error is checked here, never the time.
TEST_F(InputBounds, HundredThousandUnknownKeysAreReportedAsSuch) {
  std::string text = "known: 1\n";
  for (int i = 0; i < 100000; ++i) text += "unknown_" + std::to_string(i) + ": " + "1\n";
  const std::string path = write("many.yaml", text);
  Params p = loadConfigFile(path);
  EXPECT_EQ(p.keys().size(), 100001u);
  EXPECT_EQ(p.getInt("known"), 1);
  EXPECT_TRUE(p.has("unknown_99999"));
  EXPECT_FALSE(p.has("unknown_100000"));
  const std::string msg = errorOf<ConfigError>([&] { p.rejectUnusedKeys("test"); });
  EXPECT_CONTAINS(msg, path + ":2:12: unknown_0: unknown key for test");
  EXPECT_CONTAINS(msg, "and 99980 more unknown keys");
}

// The key index must behave as the plain list did: insertion order, renames
// by aliases, erase, duplicates, overrides, in maps above the index size.
TEST_F(InputBounds, IndexedMapsKeepOrderAliasesEraseAndDuplicates) {
  std::string text;
  for (int i = 0; i < 20; ++i) text += "k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
  Params p = parseConfig(text + "old: 7\n", "big.yaml");
  p.declareAlias("old", "new");
  EXPECT_EQ(p.getInt("new"), 7);
  EXPECT_FALSE(p.has("old"));
  p.erase("k3");
  EXPECT_FALSE(p.has("k3"));
  EXPECT_EQ(p.getInt("k4"), 4);
  EXPECT_EQ(p.getInt("k19"), 19);
  p.set("k3", std::int64_t{33});
  const auto keys = p.keys();
  ASSERT_EQ(keys.size(), 21u);
  EXPECT_EQ(keys[2], "k2");
  EXPECT_EQ(keys[3], "k4");
  EXPECT_EQ(keys[18], "k19");
  EXPECT_EQ(keys[19], "new");
  EXPECT_EQ(keys[20], "k3");
  p.applyOverride("k10=100");
  EXPECT_EQ(p.getInt("k10"), 100);
  // Both spellings in one layer: still an error naming both lines.
  Params both = parseConfig(text + "old: 1\nnew: 2\n", "both.yaml");
  EXPECT_CONTAINS(errorOf<ConfigError>([&] { both.declareAlias("old", "new"); }), "both.yaml:21");
  // Alias in a later layer over a canonical key in an indexed map.
  Params base = parseConfig(text + "new: 1\n", "base.yaml");
  base.merge(parseConfig("old: 2\n", "over.yaml"));
  base.declareAlias("old", "new");
  EXPECT_EQ(base.getInt("new"), 2);
  EXPECT_EQ(base.keys().size(), 21u);
  EXPECT_EQ(base.keys()[20], "new");
  EXPECT_CONTAINS(errorOf<ConfigError>([&] { parseConfig(text + "k5: 1\n", "dup.yaml"); }),
                  "dup.yaml:21: duplicate key 'k5'");
}

// Every map loader refuses a FIFO (which would block) and /dev/zero (which
// never ends) at once, with a FileFormatError naming the path.
TEST_F(InputBounds, EveryMapLoaderRefusesSpecialFilesWithThePath) {
  const std::string fifo = dir_.file("input.map");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string good_map = std::string(QPLAN_SHARED_DATA_DIR) + "/movingai/empty-16-16.map";
  const std::string ros_fifo_image =
      write("fifo_image.yaml",
            "image: input.map\nresolution: 0.05\norigin: [0, 0, 0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string ros_zero_image =
      write("zero_image.yaml",
            "image: /dev/zero\nresolution: 0.05\norigin: [0, 0, 0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const GridMap map = maps::loadMovingAiMap(good_map);
  struct Case {
    const char* what;
    std::function<void(const std::string&)> load;
  };
  const std::vector<Case> cases = {
      {".map", [](const std::string& p) { maps::loadMovingAiMap(p); }},
      {".scen", [](const std::string& p) { maps::loadMovingAiScenario(p); }},
      {".scen with map", [&](const std::string& p) { maps::loadMovingAiScenario(p, map); }},
      {"ROS yaml", [](const std::string& p) { maps::loadRosMapYaml(p); }},
      {"PPM", [](const std::string& p) { maps::loadOmplPpm(p); }},
      {"OMPL text grid", [](const std::string& p) { maps::loadOmplTextGrid(p); }},
      {"any map file", [](const std::string& p) { maps::loadMapFile(p); }},
  };
  for (const auto& c : cases)
    for (const std::string& path : {fifo, std::string("/dev/zero")}) {
      SCOPED_TRACE(std::string(c.what) + " " + path);
      const std::string msg = errorOf<FileFormatError>([&] { c.load(path); });
      // loadMapFile picks the format by extension; /dev/zero has none.
      const bool by_extension = std::string(c.what) == "any map file" && path == "/dev/zero";
      EXPECT_CONTAINS(
          msg, path + (by_extension ? ": expected a map file ending in" : ": not a regular file"));
    }
  // The ROS yaml's image: the error names the image.
  EXPECT_CONTAINS(errorOf<FileFormatError>([&] { maps::loadRosMap(ros_fifo_image); }),
                  fifo + ": not a regular file");
  EXPECT_CONTAINS(errorOf<FileFormatError>([&] { maps::loadRosMap(ros_zero_image); }),
                  "/dev/zero: not a regular file");
}

// ---- MovingAI scenario rows against the map (issue #10: ratios of 11.3 and
// 0.497 came from rows the loader trusted).

// 5x3, y-down as written: a wall in column 2 with a gap in the bottom row.
const char* kWallMap =
    "type octile\nheight 3\nwidth 5\nmap\n"
    "..@..\n"
    "..@..\n"
    ".....\n";
// The same size, no wall: rows written for it are wrong on kWallMap.
const char* kOpenMap = "type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n";

TEST_F(InputBounds, ScenarioRowsAreCheckedAgainstTheMap) {
  const GridMap wall = maps::loadMovingAiMap(write("wall.map", kWallMap));
  const GridMap open = maps::loadMovingAiMap(write("open.map", kOpenMap));
  // (0,0) -> (4,0) around the wall's gap: 1+√2+... = 2·√2 + 2 on the wall map; 4 on the open map.
  const std::string good = "0\tm.map\t5\t3\t0\t0\t4\t0\t6.82842712\n";
  EXPECT_EQ(maps::loadMovingAiScenario(write("good.scen", "version 1\n" + good), wall).size(), 1u);
  struct Case {
    const char* name;
    std::string row;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"wrong_length", "0\tm.map\t5\t3\t0\t0\t4\t0\t11.5\n", {"11.50000000", "6.82842712"}},
      {"zero_length", "0\tm.map\t5\t3\t0\t0\t4\t0\t0\n", {"0.00000000", "6.82842712"}},
      {"other_map", "0\tm.map\t5\t3\t0\t0\t4\t0\t4.00000000\n", {"4.00000000", "6.82842712"}},
      {"start_is_goal", "0\tm.map\t5\t3\t1\t1\t1\t1\t0\n", {"the same cell"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path =
        write(std::string(c.name) + ".scen", "version 1\n" + good + "\n" + c.row);
    const std::string msg =
        errorOf<FileFormatError>([&] { maps::loadMovingAiScenario(path, wall); });
    EXPECT_CONTAINS(msg, path + ":4: ");  // the bad row's line (after a blank one)
    for (const auto& n : c.needles) EXPECT_CONTAINS(msg, n);
    if (c.needles.size() == 2) {
      EXPECT_CONTAINS(msg, "scenario_check: warn");
    }
  }
  // Unreachable: a map whose wall has no gap.
  const GridMap closed = maps::loadMovingAiMap(
      write("closed.map", "type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n"));
  const std::string unreachable = write("unreachable.scen", "version 1\n" + good);
  const std::string msg =
      errorOf<FileFormatError>([&] { maps::loadMovingAiScenario(unreachable, closed); });
  EXPECT_CONTAINS(msg, unreachable + ":2: ");
  EXPECT_CONTAINS(msg, "cannot be reached");
  // The open map's own row is right there.
  EXPECT_EQ(maps::loadMovingAiScenario(write("open.scen",
                                             "version 1\n0\tm.map\t5\t3\t0\t0\t4\t0"
                                             "\t4.00000000\n"),
                                       open)
                .size(),
            1u);
  // Printed precision: 8 decimals pass, and so does a length rounded to 5.
  EXPECT_EQ(maps::loadMovingAiScenario(
                write("rounded.scen", "version 1\n0\tm.map\t5\t3\t0\t0\t4\t0\t6.82843\n"), wall)
                .size(),
            1u);
}

TEST_F(InputBounds, ScenarioCheckWarnDropsBadRowsAndReportsEach) {
  const GridMap wall = maps::loadMovingAiMap(write("wall.map", kWallMap));
  const std::string good = "0\tm.map\t5\t3\t0\t0\t4\t0\t6.82842712\n";
  const std::string path =
      write("mixed.scen", "version 1\n" + good + "0\tm.map\t5\t3\t0\t0\t4\t0\t4\n" + good +
                              "0\tm.map\t5\t3\t1\t1\t1\t1\t0\n");
  std::vector<std::string> warnings;
  const auto rows = maps::loadMovingAiScenario(path, wall, maps::ScenarioCheck::Warn, &warnings);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_EQ(rows[1].line, 4);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_CONTAINS(warnings[0], path + ":3: ");
  EXPECT_CONTAINS(warnings[1], path + ":5: ");
  // Structural defects stay errors under warn.
  const std::string blocked = write("blocked.scen", "version 1\n0\tm.map\t5\t3\t2\t0\t4\t0\t3\n");
  EXPECT_CONTAINS(errorOf<FileFormatError>([&] {
                    maps::loadMovingAiScenario(blocked, wall, maps::ScenarioCheck::Warn, &warnings);
                  }),
                  "obstacle");
}

// Every committed scenario passes the check (tests/data, configs/bench).
TEST_F(InputBounds, EveryCommittedScenarioPassesTheCheck) {
  const std::string dir = std::string(QPLAN_SHARED_DATA_DIR) + "/movingai/";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"arena.map", "arena.map.scen"},
      {"empty-16-16.map", "empty-16-16-random-1.scen"},
      {"empty-32-32.map", "empty-32-32-random-1.scen"},
      {"maze-32-32-2.map", "maze-32-32-2-random-1.scen"},
      {"random-32-32-10.map", "random-32-32-10-random-1.scen"},
      {"room-32-32-4.map", "room-32-32-4-random-1.scen"}};
  for (const auto& [map_file, scen] : files) {
    SCOPED_TRACE(scen);
    const GridMap map = maps::loadMovingAiMap(dir + map_file);
    EXPECT_EQ(maps::loadMovingAiScenario(dir + scen, map).size(),
              maps::loadMovingAiScenario(dir + scen).size());
  }
}

}  // namespace
}  // namespace qplan
