// Real map loaders (issue #4 §5): MovingAI .map/.scen, ROS map_server
// YAML + PGM, OMPL maze PPM and OMPL's text grid, on the files in
// tests/data/real_maps (a copy of ../shared/data) and on small synthetic files
// written to a temp folder.
//
// The expected contents of the real files are read here with independent,
// minimal readers of the raw bytes (not the loaders), so the orientation flip
// and the cell classification are checked cell by cell.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/temp_dir.hpp"

namespace qplan::maps {
namespace {

namespace fs = std::filesystem;

const std::string kData = QPLAN_SHARED_DATA_DIR;
const std::string kMovingAi = kData + "/movingai/";

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "'" << (haystack) << "' does not contain '" << (needle) << "'"

// Runs `f`, expects a FileFormatError and returns its message.
template <class F>
std::string formatError(F&& f) {
  try {
    f();
  } catch (const FileFormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected FileFormatError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected FileFormatError, nothing thrown";
  return {};
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Minimal binary Netpbm reader for the real files: magic, then width, height,
// maxval (comments allowed), one whitespace byte, 8-bit samples.
struct RawImage {
  int width = 0, height = 0, maxval = 0, channels = 1;
  std::vector<int> samples;
  int at(int column, int row, int channel = 0) const {
    return samples[(static_cast<std::size_t>(row) * width + column) * channels + channel];
  }
};
RawImage readRawImage(const std::string& path) {
  const std::string bytes = readBytes(path);
  RawImage img;
  img.channels = bytes[1] == '6' ? 3 : 1;
  std::size_t pos = 2;
  int fields[3] = {};
  for (int& field : fields) {
    while (std::isspace(static_cast<unsigned char>(bytes[pos])) || bytes[pos] == '#') {
      if (bytes[pos] == '#')
        while (bytes[pos] != '\n') ++pos;
      else
        ++pos;
    }
    std::size_t used = 0;
    field = std::stoi(bytes.substr(pos, 12), &used);
    pos += used;
  }
  ++pos;
  img.width = fields[0];
  img.height = fields[1];
  img.maxval = fields[2];
  for (std::size_t i = pos; i < bytes.size(); ++i)
    img.samples.push_back(static_cast<unsigned char>(bytes[i]));
  EXPECT_EQ(img.samples.size(), static_cast<std::size_t>(img.width) * img.height * img.channels);
  return img;
}

// ---------------------------------------------------------------------------
// MovingAI maps
// ---------------------------------------------------------------------------

struct MovingAiCase {
  const char* map;
  const char* scen;
  int width;
  int height;
  int scen_rows;
};
const MovingAiCase kMovingAiCases[] = {
    {"arena.map", "arena.map.scen", 49, 49, 130},
    {"empty-16-16.map", "empty-16-16-random-1.scen", 16, 16, 128},
    {"empty-32-32.map", "empty-32-32-random-1.scen", 32, 32, 512},
    {"maze-32-32-2.map", "maze-32-32-2-random-1.scen", 32, 32, 333},
    {"random-32-32-10.map", "random-32-32-10-random-1.scen", 32, 32, 461},
    {"room-32-32-4.map", "room-32-32-4-random-1.scen", 32, 32, 341},
};

TEST(MovingAiMap, CoordinateConversionFlipsRows) {
  EXPECT_EQ(movingAiToGridCell(0, 0, 32), (GridCell{0, 31}));  // top-left -> top-left
  EXPECT_EQ(movingAiToGridCell(5, 31, 32), (GridCell{5, 0}));  // bottom row -> y = 0
  EXPECT_EQ(movingAiToGridCell(19, 26, 49), (GridCell{19, 22}));
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 5; ++x) {
      const GridCell c = movingAiToGridCell(x, y, 7);
      EXPECT_EQ(gridCellToMovingAi(c, 7), (GridCell{x, y}));
    }
}

TEST(MovingAiMap, EveryRealMapLoadsCellByCell) {
  for (const auto& tc : kMovingAiCases) {
    SCOPED_TRACE(tc.map);
    const std::string path = kMovingAi + tc.map;
    const GridMap map = loadMovingAiMap(path);
    ASSERT_EQ(map.width(), tc.width);
    ASSERT_EQ(map.height(), tc.height);
    EXPECT_EQ(map.resolution(), 1.0);
    EXPECT_EQ(map.origin(), Eigen::Vector2d(0, 0));
    const std::vector<std::string> lines = readLines(path);
    ASSERT_EQ(lines.size(), 4u + tc.height);
    int blocked_chars = 0;
    for (int r = 0; r < tc.height; ++r) {
      const std::string& row = lines[4 + r];
      ASSERT_EQ(static_cast<int>(row.size()), tc.width);
      for (int c = 0; c < tc.width; ++c) {
        const bool blocked = std::string("@OTW").find(row[c]) != std::string::npos;
        blocked_chars += blocked;
        // File row r is the map's row height - 1 - r.
        EXPECT_EQ(map.occupied(c, tc.height - 1 - r), blocked) << c << "," << r;
      }
    }
    EXPECT_EQ(map.occupiedCount(), blocked_chars);
  }
}

TEST(MovingAiMap, SpotChecksShowTheFlip) {
  // maze-32-32-2: file row 0 is all '@'; the last file row is
  // "@.....@.....@...........@.......".
  const GridMap maze = loadMovingAiMap(kMovingAi + "maze-32-32-2.map");
  for (int x = 0; x < 32; ++x) EXPECT_TRUE(maze.occupied(x, 31)) << x;  // top
  EXPECT_TRUE(maze.occupied(0, 0));
  EXPECT_FALSE(maze.occupied(1, 0));
  EXPECT_TRUE(maze.occupied(6, 0));
  EXPECT_TRUE(maze.occupied(12, 0));
  EXPECT_FALSE(maze.occupied(31, 0));
  // File row 1 "@..@..@...": (3, 1) blocked, (1, 1) free.
  EXPECT_TRUE(maze.occupied(3, 30));
  EXPECT_FALSE(maze.occupied(1, 30));
  EXPECT_EQ(maze.occupiedCount(), 358);

  const GridMap arena = loadMovingAiMap(kMovingAi + "arena.map");
  EXPECT_EQ(arena.occupiedCount(), 347);  // 'T' trees
  // File row 7 "T.......................TT......" -> y = 41: x 24, 25 trees.
  EXPECT_TRUE(arena.occupied(24, 41));
  EXPECT_TRUE(arena.occupied(25, 41));
  EXPECT_FALSE(arena.occupied(23, 41));
  EXPECT_FALSE(arena.occupied(24, 7));  // the unflipped position is free

  EXPECT_EQ(loadMovingAiMap(kMovingAi + "empty-32-32.map").occupiedCount(), 0);
  EXPECT_EQ(loadMovingAiMap(kMovingAi + "random-32-32-10.map").occupiedCount(), 102);
  EXPECT_EQ(loadMovingAiMap(kMovingAi + "room-32-32-4.map").occupiedCount(), 342);
}

// ---------------------------------------------------------------------------
// Octile shortest path
// ---------------------------------------------------------------------------

TEST(OctileShortestPath, SmallMaps) {
  GridMap open(5, 5);
  EXPECT_DOUBLE_EQ(*octileShortestPath(open, {0, 0}, {4, 2}), 2.0 * std::sqrt(2.0) + 2.0);
  EXPECT_DOUBLE_EQ(*octileShortestPath(open, {3, 3}, {3, 3}), 0.0);

  // A diagonal squeeze between two obstacles: corner cutting decides.
  GridMap squeeze(2, 2);
  squeeze.setOccupied(1, 0, true);
  squeeze.setOccupied(0, 1, true);
  EXPECT_FALSE(octileShortestPath(squeeze, {0, 0}, {1, 1}).has_value());
  EXPECT_DOUBLE_EQ(*octileShortestPath(squeeze, {0, 0}, {1, 1}, CornerCutting::Allow),
                   std::sqrt(2.0));

  // One blocked orthogonal neighbour is enough to forbid the diagonal.
  GridMap corner(2, 2);
  corner.setOccupied(1, 0, true);
  EXPECT_DOUBLE_EQ(*octileShortestPath(corner, {0, 0}, {1, 1}), 2.0);
  EXPECT_DOUBLE_EQ(*octileShortestPath(corner, {0, 0}, {1, 1}, CornerCutting::Allow),
                   std::sqrt(2.0));

  // Occupied ends, off-map ends, walled-off goals.
  EXPECT_FALSE(octileShortestPath(corner, {1, 0}, {0, 0}).has_value());
  EXPECT_FALSE(octileShortestPath(corner, {0, 0}, {5, 5}).has_value());
  GridMap wall(3, 3);
  for (int y = 0; y < 3; ++y) wall.setOccupied(1, y, true);
  EXPECT_FALSE(octileShortestPath(wall, {0, 0}, {2, 2}).has_value());
}

// ---------------------------------------------------------------------------
// MovingAI scenarios
// ---------------------------------------------------------------------------

TEST(MovingAiScenario, FirstRowsAsInTheFile) {
  // "0  arena.map  49  49  19  26  19  29  3.00000000"
  const auto rows = loadMovingAiScenario(kMovingAi + "arena.map.scen");
  ASSERT_EQ(rows.size(), 130u);
  EXPECT_EQ(rows[0].bucket, 0);
  EXPECT_EQ(rows[0].map, "arena.map");
  EXPECT_EQ(rows[0].width, 49);
  EXPECT_EQ(rows[0].height, 49);
  EXPECT_EQ(rows[0].start, (GridCell{19, 48 - 26}));
  EXPECT_EQ(rows[0].goal, (GridCell{19, 48 - 29}));
  EXPECT_DOUBLE_EQ(rows[0].optimal_length, 3.0);
  EXPECT_EQ(rows[0].line, 2);
  // "16  maze-32-32-2.map  32  32  15  2  1  27  64.31370850"
  const auto maze = loadMovingAiScenario(kMovingAi + "maze-32-32-2-random-1.scen");
  EXPECT_EQ(maze[0].bucket, 16);
  EXPECT_EQ(maze[0].start, (GridCell{15, 29}));
  EXPECT_EQ(maze[0].goal, (GridCell{1, 4}));
  EXPECT_DOUBLE_EQ(maze[0].optimal_length, 64.31370850);
}

// Every row of every .scen: parses against its map, start and goal free,
// bucket = floor(length / 4), and the length equals the octile shortest path
// without corner cutting on the loaded (flipped) map.
TEST(MovingAiScenario, EveryRowMatchesAnOctileSearch) {
  for (const auto& tc : kMovingAiCases) {
    SCOPED_TRACE(tc.scen);
    const GridMap map = loadMovingAiMap(kMovingAi + tc.map);
    const auto rows = loadMovingAiScenario(kMovingAi + tc.scen, map);
    ASSERT_EQ(static_cast<int>(rows.size()), tc.scen_rows);
    for (const auto& row : rows) {
      SCOPED_TRACE("line " + std::to_string(row.line));
      EXPECT_EQ(row.map, tc.map);
      EXPECT_FALSE(map.occupied(row.start));
      EXPECT_FALSE(map.occupied(row.goal));
      EXPECT_EQ(row.bucket, static_cast<int>(std::floor(row.optimal_length / 4.0)));
      const auto length = octileShortestPath(map, row.start, row.goal);
      ASSERT_TRUE(length.has_value());
      EXPECT_NEAR(*length, row.optimal_length, 1e-6 * std::max(1.0, row.optimal_length));
    }
  }
}

TEST(MovingAiScenario, RejectsAScenarioForAnotherMap) {
  const GridMap small = loadMovingAiMap(kMovingAi + "empty-16-16.map");
  const std::string scen = kMovingAi + "empty-32-32-random-1.scen";
  const std::string msg = formatError([&] { loadMovingAiScenario(scen, small); });
  EXPECT_CONTAINS(msg, scen + ":2: ");
  EXPECT_CONTAINS(msg, "32x32");
  EXPECT_CONTAINS(msg, "16x16");
}

// ---------------------------------------------------------------------------
// ROS map_server
// ---------------------------------------------------------------------------

TEST(RosMap, TenByTen) {
  const std::string yaml_path = kData + "/ros/TenByTen.yaml";
  const RosMapYaml yaml = loadRosMapYaml(yaml_path);
  EXPECT_EQ(yaml.image, "TenByTen.pgm");
  EXPECT_EQ(fs::path(yaml.image_path), fs::path(kData) / "ros" / "TenByTen.pgm");
  EXPECT_EQ(yaml.resolution, 1.0);
  EXPECT_EQ(yaml.origin_x, 0.0);
  EXPECT_EQ(yaml.origin_y, 0.0);
  EXPECT_EQ(yaml.origin_yaw, 0.0);
  EXPECT_FALSE(yaml.negate);
  EXPECT_EQ(yaml.occupied_thresh, 0.65);
  EXPECT_EQ(yaml.free_thresh, 0.196);
  EXPECT_EQ(yaml.mode, RosMapMode::Trinary);

  const GridMap map = loadRosMap(yaml_path);
  ASSERT_EQ(map.width(), 10);
  ASSERT_EQ(map.height(), 10);
  EXPECT_EQ(map.resolution(), 1.0);
  EXPECT_EQ(map.origin(), Eigen::Vector2d(0, 0));
  // Gray values: 255 free x78, 26 and 0 (p = 0.90, 1.0) occupied x18, 51
  // (p = 0.8) occupied x2, 179 (p = 0.298) unknown x2.
  EXPECT_EQ(map.occupiedCount(), 22);
  EXPECT_EQ(loadRosMap(yaml_path, false).occupiedCount(), 20);
  // PGM row 2 = "255 x7, 26 26 26" -> y = 7; PGM row 8 "..., 0 0 0" -> y = 1.
  EXPECT_TRUE(map.occupied(7, 7));
  EXPECT_FALSE(map.occupied(7, 2));  // the unflipped position is free
  EXPECT_TRUE(map.occupied(9, 1));
  EXPECT_TRUE(map.occupied(4, 6));  // row 3 col 4, gray 51
  EXPECT_TRUE(map.occupied(0, 4));  // row 5 col 0, gray 179: unknown
  EXPECT_FALSE(loadRosMap(yaml_path, false).occupied(0, 4));
  for (int x = 0; x < 10; ++x) EXPECT_FALSE(map.occupied(x, 9));  // PGM row 0: all 255
}

TEST(RosMap, RealMapsCellByCell) {
  for (const char* name : {"ros/TenByTen", "ros/turtlebot3/map", "ros/map_circular"}) {
    SCOPED_TRACE(name);
    const std::string yaml_path = kData + "/" + name + ".yaml";
    const RawImage raw = readRawImage(kData + "/" + name + ".pgm");
    const RosMapYaml yaml = loadRosMapYaml(yaml_path);
    for (bool unknown_is_occupied : {true, false}) {
      const GridMap map = loadRosMap(yaml_path, unknown_is_occupied);
      ASSERT_EQ(map.width(), raw.width);
      ASSERT_EQ(map.height(), raw.height);
      int mismatches = 0;
      for (int r = 0; r < raw.height; ++r)
        for (int c = 0; c < raw.width; ++c) {
          const double p = (255.0 - raw.at(c, r)) / 255.0;
          const bool occupied =
              p > yaml.occupied_thresh || (p >= yaml.free_thresh && unknown_is_occupied);
          mismatches += map.occupied(c, raw.height - 1 - r) != occupied;
        }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

TEST(RosMap, Turtlebot3) {
  const std::string yaml_path = kData + "/ros/turtlebot3/map.yaml";
  const RosMapYaml yaml = loadRosMapYaml(yaml_path);
  EXPECT_EQ(yaml.resolution, 0.05);
  EXPECT_EQ(yaml.origin_x, -10.0);
  EXPECT_EQ(yaml.origin_y, -10.0);
  EXPECT_EQ(yaml.occupied_thresh, 0.65);
  EXPECT_EQ(yaml.free_thresh, 0.196);
  const GridMap map = loadRosMap(yaml_path);
  ASSERT_EQ(map.width(), 384);
  ASSERT_EQ(map.height(), 384);
  EXPECT_EQ(map.resolution(), 0.05);
  EXPECT_EQ(map.origin(), Eigen::Vector2d(-10.0, -10.0));
  // 795 pixels of gray 0, 7939 of 254 (free), 138722 of 205 (unknown).
  EXPECT_EQ(map.occupiedCount(), 795 + 138722);
  const GridMap optimistic = loadRosMap(yaml_path, /*unknown_is_occupied=*/false);
  EXPECT_EQ(optimistic.occupiedCount(), 795);
  // World frame: the origin is the lower-left corner of cell (0, 0).
  EXPECT_EQ(map.cellAt({-10.0 + 1e-9, -10.0 + 1e-9}), (GridCell{0, 0}));
  EXPECT_EQ(map.cellAt({0.01, 0.01}), (GridCell{200, 200}));
  // World (0, 0) is cell (200, 200), PGM row 183, gray 205: unknown space.
  EXPECT_TRUE(map.occupied(map.cellAt({0.0, 0.0})));
  EXPECT_FALSE(optimistic.occupied(optimistic.cellAt({0.0, 0.0})));
}

// navigation2's map_circular.yaml carries nav2_map_server's `map_type` key
// (issue #11). The YAML is navigation2's; its image is a generated stand-in
// (tests/data/real_maps/README.md).
TEST(RosMap, Nav2MapCircularWithMapTypeOccupancy) {
  const std::string yaml_path = kData + "/ros/map_circular.yaml";
  const RosMapYaml yaml = loadRosMapYaml(yaml_path);
  EXPECT_EQ(yaml.image, "map_circular.pgm");
  EXPECT_EQ(yaml.resolution, 0.05);
  EXPECT_EQ(yaml.origin_x, -10.0);
  EXPECT_EQ(yaml.origin_y, -10.0);
  const GridMap map = loadMapFile(yaml_path);
  ASSERT_EQ(map.width(), 384);
  ASSERT_EQ(map.height(), 384);
  // The stand-in's room: world (0, 0) is inside its centre pillar, (2, 2) free.
  EXPECT_TRUE(map.occupied(map.cellAt({0.0, 0.0})));
  EXPECT_FALSE(map.occupied(map.cellAt({2.0, 2.0})));
}

// ---------------------------------------------------------------------------
// OMPL maze PPM and text grid
// ---------------------------------------------------------------------------

TEST(OmplPpm, ThinMaze) {
  const std::string path = kData + "/ompl/thin.ppm";
  const PpmMaze maze = loadOmplPpm(path);
  ASSERT_EQ(maze.map.width(), 450);
  ASSERT_EQ(maze.map.height(), 450);
  // Pure red at image (167, 282), pure green at image (52, 52), one each.
  ASSERT_TRUE(maze.start.has_value());
  ASSERT_TRUE(maze.goal.has_value());
  EXPECT_EQ(*maze.start, (GridCell{167, 449 - 282}));
  EXPECT_EQ(*maze.goal, (GridCell{52, 449 - 52}));
  EXPECT_EQ(maze.start_pixels, 1);
  EXPECT_EQ(maze.goal_pixels, 1);
  EXPECT_FALSE(maze.map.occupied(*maze.start));
  EXPECT_FALSE(maze.map.occupied(*maze.goal));

  const RawImage raw = readRawImage(path);
  int black = 0, mismatches = 0;
  for (int r = 0; r < raw.height; ++r)
    for (int c = 0; c < raw.width; ++c) {
      const bool is_black = raw.at(c, r, 0) == 0 && raw.at(c, r, 1) == 0 && raw.at(c, r, 2) == 0;
      black += is_black;
      mismatches += maze.map.occupied(c, raw.height - 1 - r) != is_black;
    }
  EXPECT_EQ(black, 158995);
  EXPECT_EQ(maze.map.occupiedCount(), black);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(loadMapFile(path).occupiedCount(), black);
  // The markers are joined through the maze (8-connected, no corner cutting).
  const auto length = octileShortestPath(maze.map, *maze.start, *maze.goal);
  ASSERT_TRUE(length.has_value());
  EXPECT_GT(*length, 0.0);
}

TEST(OmplTextGrid, Env1) {
  const std::string path = kData + "/ompl/env1.txt";
  const OmplTextGrid env = loadOmplTextGrid(path);
  ASSERT_EQ(env.map.width(), 15);
  ASSERT_EQ(env.map.height(), 15);
  ASSERT_TRUE(env.start.has_value());
  ASSERT_TRUE(env.goal.has_value());
  EXPECT_EQ(*env.start, (GridCell{0, 0}));
  EXPECT_EQ(*env.goal, (GridCell{14, 14}));
  EXPECT_FALSE(env.map.occupied(*env.start));
  EXPECT_FALSE(env.map.occupied(*env.goal));

  // Raw: line 4 + i of the file is OMPL's grid[i][*]; cell (x = i, y = j).
  const std::vector<std::string> lines = readLines(path);
  ASSERT_EQ(lines.size(), 4u + 15u);
  int ones = 0;
  for (int i = 0; i < 15; ++i) {
    std::istringstream in(lines[4 + i]);
    for (int j = 0; j < 15; ++j) {
      int v = -1;
      in >> v;
      ones += v == 1;
      EXPECT_EQ(env.map.occupied(i, j), v == 1) << i << "," << j;
    }
  }
  EXPECT_EQ(env.map.occupiedCount(), ones);
  // Grid line 6 "0 0 0 0 0 0 0 0 0 0 0 1 0 0 0": grid[6][11] = 1, while
  // grid[11][6] = 0, so the transpose would differ here.
  EXPECT_TRUE(env.map.occupied(6, 11));
  EXPECT_FALSE(env.map.occupied(11, 6));
  // OMPL's own start/goal are joined on the loaded map.
  EXPECT_TRUE(octileShortestPath(env.map, *env.start, *env.goal).has_value());
}

// OMPL's own env2.txt: discretization 100 x 1200, written as 1200 lines of
// 100 values, read in stream order as OMPL does (issue #11).
TEST(OmplTextGrid, Env2IsReadInStreamOrder) {
  const std::string path = kData + "/ompl/env2.txt";
  const OmplTextGrid env = loadOmplTextGrid(path);
  ASSERT_EQ(env.map.width(), 100);
  ASSERT_EQ(env.map.height(), 1200);
  EXPECT_EQ(env.start, (GridCell{0, 0}));
  EXPECT_EQ(env.goal, (GridCell{99, 999}));

  // Raw: the values after "environment:", in stream order; value k is OMPL's
  // grid[k / 1200][k % 1200], cell (x = k / 1200, y = k % 1200).
  const std::vector<std::string> lines = readLines(path);
  ASSERT_EQ(lines.size(), 4u + 1200u);
  EXPECT_EQ(lines[3], "environment:");
  std::vector<int> values;
  for (std::size_t i = 4; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    for (int v; in >> v;) values.push_back(v);
  }
  ASSERT_EQ(values.size(), 120000u);
  int ones = 0, mismatches = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    ones += values[k] == 1;
    mismatches += env.map.occupied(static_cast<int>(k / 1200), static_cast<int>(k % 1200)) !=
                  (values[k] == 1);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(env.map.occupiedCount(), ones);
  EXPECT_FALSE(env.map.occupied(*env.start));
  EXPECT_FALSE(env.map.occupied(*env.goal));
  // File line 5 (the first grid line) holds values 0..99: x = 0, y = 0..99;
  // its "1 1" at positions 6, 7 are cells (0, 6) and (0, 7).
  EXPECT_TRUE(env.map.occupied(0, 6));
  // The transposed reading would differ: cell (6, 0) is value 7200 (grid
  // line 73, position 0), which is free.
  EXPECT_FALSE(env.map.occupied(6, 0));
  EXPECT_EQ(loadMapFile(path).occupiedCount(), ones);
}

// ---------------------------------------------------------------------------
// Dispatch
// ---------------------------------------------------------------------------

TEST(LoadMapFile, DispatchesByExtension) {
  EXPECT_EQ(loadMapFile(kMovingAi + "maze-32-32-2.map").occupiedCount(), 358);
  EXPECT_EQ(loadMapFile(kData + "/ros/TenByTen.yaml").occupiedCount(), 22);
  EXPECT_EQ(loadMapFile(kData + "/ros/TenByTen.yaml", false).occupiedCount(), 20);
  EXPECT_EQ(loadMapFile(kData + "/ompl/env1.txt").width(), 15);
  EXPECT_CONTAINS(formatError([&] { loadMapFile(kData + "/ros/TenByTen.pgm"); }), "YAML");
  EXPECT_CONTAINS(formatError([&] { loadMapFile(kMovingAi + "arena.map.scen"); }),
                  "loadMovingAiScenario");
  EXPECT_CONTAINS(formatError([&] { loadMapFile("/nonexistent/x.bmp"); }), ".bmp");
}

// ---------------------------------------------------------------------------
// Synthetic files
// ---------------------------------------------------------------------------

class MapFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& relative, const std::string& text) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // A map_server YAML next to `image`, with the given extra/overridden lines.
  std::string yaml(const std::string& name, const std::string& image,
                   const std::string& thresholds = "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                   const std::string& extra = "", const std::string& negate = "0") {
    return write(name, "image: " + image + "\nresolution: 0.5\norigin: [1.5, -2.0, 0.0]\nnegate: " +
                           negate + "\n" + thresholds + extra);
  }
  const TempDir tmp_{"qplan_map_files_test"};
  const fs::path dir_ = tmp_.path();
};

// --- MovingAI ---------------------------------------------------------------

TEST_F(MapFiles, MovingAiAllTerrainCharactersAndCrlf) {
  const std::string path =
      write("t.map", "type octile\r\nheight 2\r\nwidth 4\r\nmap\r\n.GSW\r\n@OT.\r\n\r\n");
  const GridMap map = loadMovingAiMap(path);
  ASSERT_EQ(map.width(), 4);
  ASSERT_EQ(map.height(), 2);
  // Top file row ".GSW" is y = 1: '.', 'G', 'S' free, 'W' blocked.
  EXPECT_FALSE(map.occupied(0, 1));
  EXPECT_FALSE(map.occupied(1, 1));
  EXPECT_FALSE(map.occupied(2, 1));
  EXPECT_TRUE(map.occupied(3, 1));
  EXPECT_TRUE(map.occupied(0, 0));
  EXPECT_TRUE(map.occupied(1, 0));
  EXPECT_TRUE(map.occupied(2, 0));
  EXPECT_FALSE(map.occupied(3, 0));
}

TEST_F(MapFiles, MovingAiMalformed) {
  const std::string header = "type octile\nheight 2\nwidth 3\nmap\n";
  struct Case {
    const char* name;
    std::string text;
    const char* where;  // ":<line>: "
    const char* what;
  };
  const Case cases[] = {
      {"empty", "", ":1: ", "type octile"},
      {"type", "type tile\nheight 2\nwidth 3\nmap\n...\n...\n", ":1: ", "\"octile\""},
      {"height_word", "type octile\nrows 2\nwidth 3\nmap\n", ":2: ", "height <rows>"},
      {"height_nan", "type octile\nheight two\nwidth 3\nmap\n", ":2: ", "\"two\""},
      {"height_zero", "type octile\nheight 0\nwidth 3\nmap\n", ":2: ", "1..1048576"},
      {"width_neg", "type octile\nheight 2\nwidth -3\nmap\n", ":3: ", "\"-3\""},
      {"no_map_line", "type octile\nheight 2\nwidth 3\n...\n...\n", ":4: ", "\"map\""},
      {"header_eof", "type octile\nheight 2\n", ":3: ", "end of file"},
      {"short_row", header + "...\n..\n", ":6: ", "3 characters"},
      {"long_row", header + "....\n...\n", ":5: ", "found 4"},
      {"bad_char", header + "...\n.x.\n", ":6: ", "column 1"},
      {"tab_char", header + "...\n.\t.\n", ":6: ", "0x09"},
      {"few_rows", header + "...\n", ":6: ", "found end of file after 1"},
      {"extra_row", header + "...\n...\n...\n", ":7: ", "end of the file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(std::string(c.name) + ".map", c.text);
    const std::string msg = formatError([&] { loadMovingAiMap(path); });
    EXPECT_CONTAINS(msg, path + c.where);
    EXPECT_CONTAINS(msg, c.what);
  }
  const std::string missing = (dir_ / "missing.map").string();
  const std::string msg = formatError([&] { loadMovingAiMap(missing); });
  EXPECT_CONTAINS(msg, missing + ": ");
  EXPECT_CONTAINS(msg, "no such file");
  EXPECT_CONTAINS(formatError([&] { loadMovingAiMap(dir_.string()); }), "directory");
}

TEST_F(MapFiles, MovingAiScenarioMalformed) {
  const std::string map_path = write("m.map", "type octile\nheight 2\nwidth 3\nmap\n..@\n...\n");
  const GridMap map = loadMovingAiMap(map_path);
  const std::string ok = "0\tm.map\t3\t2\t0\t0\t1\t1\t1.41421356\n";
  {
    const auto rows = loadMovingAiScenario(write("ok.scen", "version 1\n" + ok + "\n"), map);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].start, (GridCell{0, 1}));
    EXPECT_EQ(rows[0].goal, (GridCell{1, 0}));
  }
  struct Case {
    const char* name;
    std::string text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"empty", "", ":1: ", "version 1"},
      {"no_version", ok, ":1: ", "version 1"},
      {"fields", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t1\n", ":2: ", "found 8"},
      {"not_int", "version 1\n" + ok + "0\tm.map\t3\t2\tx\t0\t1\t1\t1\n", ":3: ", "start x"},
      {"float_int", "version 1\n0\tm.map\t3\t2\t0.5\t0\t1\t1\t1\n", ":2: ", "\"0.5\""},
      {"bucket", "version 1\n-1\tm.map\t3\t2\t0\t0\t1\t1\t1\n", ":2: ", "bucket"},
      {"outside", "version 1\n0\tm.map\t3\t2\t3\t0\t1\t1\t1\n", ":2: ", "start (x, y) = (3, 0)"},
      {"goal_out", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t2\t1\n", ":2: ", "goal"},
      {"length", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t1\t-1\n", ":2: ", "optimal length"},
      {"length_nan", "version 1\n0\tm.map\t3\t2\t0\t0\t1\t1\tnan\n", ":2: ", "\"nan\""},
      {"size", "version 1\n0\tm.map\t0\t2\t0\t0\t1\t1\t1\n", ":2: ", "width"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(std::string(c.name) + ".scen", c.text);
    const std::string msg = formatError([&] { loadMovingAiScenario(path); });
    EXPECT_CONTAINS(msg, path + c.where);
    EXPECT_CONTAINS(msg, c.what);
  }
  // Against the map: the size must match, start and goal must be free.
  const std::string other = write("other.scen", "version 1\n0\tm.map\t4\t2\t0\t0\t1\t1\t1\n");
  EXPECT_CONTAINS(formatError([&] { loadMovingAiScenario(other, map); }), other + ":2: ");
  const std::string blocked =
      write("blocked.scen", "version 1\n" + ok + "0\tm.map\t3\t2\t0\t0\t2\t0\t2\n");
  const std::string msg = formatError([&] { loadMovingAiScenario(blocked, map); });
  EXPECT_CONTAINS(msg, blocked + ":3: ");
  EXPECT_CONTAINS(msg, "goal (x, y) = (2, 0)");
  EXPECT_CONTAINS(msg, "obstacle");
  EXPECT_EQ(loadMovingAiScenario(blocked).size(), 2u);  // without the map, no free check
}

// --- ROS ----------------------------------------------------------------------

// Four pixels in one row: gray 0 (p = 1), 51 (p = 0.8), 204 (p = 0.2), 255 (p = 0);
// second row: 128, 100, 200, 250.
const char* kPgmP2 =
    "P2\n"
    "# a comment after the magic\n"
    "4 # width\n"
    "2\n"
    "# before the maxval\n"
    "255\n"
    "0 51 204 255\n"
    "128 100 200 250\n";

std::string pgmP5(const std::vector<int>& values, int width, int height, int maxval) {
  std::string s = "P5\n# CREATOR: test\n" + std::to_string(width) + " " + std::to_string(height) +
                  "\n" + std::to_string(maxval) + "\n";
  for (int v : values) {
    if (maxval > 255) s += static_cast<char>(v >> 8);
    s += static_cast<char>(v & 0xff);
  }
  return s;
}

TEST_F(MapFiles, RosThresholdsAreStrictAndUnknownIsConfigurable) {
  write("a.pgm", kPgmP2);
  // occupied if p > 0.8, free if p < 0.2; p == threshold is unknown.
  const std::string y = yaml("a.yaml", "a.pgm", "occupied_thresh: 0.8\nfree_thresh: 0.2\n");
  const GridMap map = loadRosMap(y);
  ASSERT_EQ(map.width(), 4);
  ASSERT_EQ(map.height(), 2);
  EXPECT_EQ(map.resolution(), 0.5);
  EXPECT_EQ(map.origin(), Eigen::Vector2d(1.5, -2.0));
  // Top PGM row is y = 1.
  EXPECT_TRUE(map.occupied(0, 1));   // p = 1: occupied
  EXPECT_TRUE(map.occupied(1, 1));   // p = 0.8 = occupied_thresh: unknown -> occupied
  EXPECT_TRUE(map.occupied(2, 1));   // p = 0.2 = free_thresh: unknown -> occupied
  EXPECT_FALSE(map.occupied(3, 1));  // p = 0: free
  const GridMap optimistic = loadRosMap(y, false);
  EXPECT_TRUE(optimistic.occupied(0, 1));
  EXPECT_FALSE(optimistic.occupied(1, 1));
  EXPECT_FALSE(optimistic.occupied(2, 1));
  EXPECT_FALSE(optimistic.occupied(3, 1));
  // Bottom row 128, 100, 200, 250: p = 0.498, 0.608, 0.216, 0.0196.
  EXPECT_TRUE(map.occupied(0, 0));
  EXPECT_FALSE(optimistic.occupied(0, 0));
  EXPECT_FALSE(optimistic.occupied(1, 0));
  EXPECT_FALSE(optimistic.occupied(3, 0));
  EXPECT_EQ(optimistic.occupiedCount(), 1);

  const RosMapYaml info = loadRosMapYaml(y);
  EXPECT_EQ(classifyRosPixel(0, 255, info), RosCell::Occupied);
  EXPECT_EQ(classifyRosPixel(51, 255, info), RosCell::Unknown);
  EXPECT_EQ(classifyRosPixel(50, 255, info), RosCell::Occupied);
  EXPECT_EQ(classifyRosPixel(204, 255, info), RosCell::Unknown);
  EXPECT_EQ(classifyRosPixel(205, 255, info), RosCell::Free);
  EXPECT_THROW(classifyRosPixel(256, 255, info), Error);
}

TEST_F(MapFiles, RosNegate) {
  write("a.pgm", kPgmP2);
  for (const char* negate : {"1", "true"}) {
    const std::string y = yaml(std::string("n") + negate + ".yaml", "a.pgm",
                               "occupied_thresh: 0.65\nfree_thresh: 0.196\n", "", negate);
    EXPECT_TRUE(loadRosMapYaml(y).negate);
    const GridMap map = loadRosMap(y, false);
    // negate: p = v / 255. Top row 0, 51, 204, 255 -> p = 0, 0.2, 0.8, 1.
    EXPECT_FALSE(map.occupied(0, 1));
    EXPECT_FALSE(map.occupied(1, 1));  // 0.2 is unknown (free here)
    EXPECT_TRUE(map.occupied(2, 1));
    EXPECT_TRUE(map.occupied(3, 1));
    EXPECT_TRUE(loadRosMap(y, true).occupied(1, 1));
  }
  const std::string f =
      yaml("f.yaml", "a.pgm", "occupied_thresh: 0.65\nfree_thresh: 0.196\n", "", "false");
  EXPECT_FALSE(loadRosMapYaml(f).negate);
}

TEST_F(MapFiles, RosP2AndP5AndSixteenBitAgree) {
  write("plain.pgm", kPgmP2);
  write("raw.pgm", pgmP5({0, 51, 204, 255, 128, 100, 200, 250}, 4, 2, 255));
  // The same grays scaled to 16 bits (x 257 keeps v / maxval exactly).
  std::vector<int> wide;
  for (int v : {0, 51, 204, 255, 128, 100, 200, 250}) wide.push_back(v * 257);
  write("wide.pgm", pgmP5(wide, 4, 2, 65535));
  const GridMap plain = loadRosMap(yaml("plain.yaml", "plain.pgm"));
  const GridMap raw = loadRosMap(yaml("raw.yaml", "raw.pgm"));
  const GridMap sixteen = loadRosMap(yaml("wide.yaml", "wide.pgm"));
  EXPECT_EQ(plain.toRows(), raw.toRows());
  EXPECT_EQ(plain.toRows(), sixteen.toRows());
  // Scale mode classifies like trinary; the image may be in a sub-folder.
  fs::create_directories(dir_ / "img");
  fs::copy_file(dir_ / "raw.pgm", dir_ / "img" / "raw.pgm");
  const GridMap scaled = loadRosMap(yaml(
      "scale.yaml", "img/raw.pgm", "occupied_thresh: 0.65\nfree_thresh: 0.196\n", "mode: scale\n"));
  EXPECT_EQ(plain.toRows(), scaled.toRows());
  EXPECT_EQ(loadRosMapYaml(dir_.string() + "/scale.yaml").mode, RosMapMode::Scale);
  // An absolute image path.
  const GridMap absolute = loadRosMap(yaml("abs.yaml", (dir_ / "raw.pgm").string()));
  EXPECT_EQ(plain.toRows(), absolute.toRows());
  // A small maxval: 0..3.
  write("tiny.pgm", "P2 2 1 3\n0 3\n");
  const GridMap tiny = loadRosMap(yaml("tiny.yaml", "tiny.pgm"));
  EXPECT_TRUE(tiny.occupied(0, 0));
  EXPECT_FALSE(tiny.occupied(1, 0));
}

TEST_F(MapFiles, RosYamlMalformed) {
  write("a.pgm", kPgmP2);
  const std::string good_tail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  struct Case {
    const char* name;
    std::string text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"syntax", "image: a.pgm\nresolution: [0.5\n", ":", "YAML"},
      {"not_map", "- 1\n- 2\n", ":1: ", "mapping"},
      {"empty", "", ":1: ", "mapping"},
      {"missing", "image: a.pgm\norigin: [0, 0, 0]\n" + good_tail, ": ", "'resolution'"},
      {"unknown", "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nresolutoin: 2\n" + good_tail,
       ":4: ", "unknown key \"resolutoin\""},
      {"duplicate", "image: a.pgm\nresolution: 1\nresolution: 2\norigin: [0,0,0]\n" + good_tail,
       ":3: ", "duplicate key"},
      {"res_neg", "image: a.pgm\nresolution: -1\norigin: [0,0,0]\n" + good_tail, ":2: ", "> 0"},
      {"res_text", "image: a.pgm\nresolution: fine\norigin: [0,0,0]\n" + good_tail,
       ":2: ", "\"fine\""},
      {"origin_len", "image: a.pgm\nresolution: 1\norigin: [0, 0]\n" + good_tail,
       ":3: ", "2 items"},
      {"origin_text", "image: a.pgm\nresolution: 1\norigin: [0, x, 0]\n" + good_tail,
       ":3: ", "'origin' y"},
      {"yaw", "image: a.pgm\nresolution: 1\norigin: [0, 0, 0.5]\n" + good_tail,
       ":3: ", "axis-aligned"},
      {"negate",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 2\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
       ":4: ", "0, 1, true or false"},
      {"occ_range",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\n"
       "occupied_thresh: 1.5\nfree_thresh: 0.196\n",
       ":5: ", "[0, 1]"},
      {"free_range",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\n"
       "occupied_thresh: 0.65\nfree_thresh: -0.1\n",
       ":6: ", "[0, 1]"},
      {"order",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\n"
       "occupied_thresh: 0.3\nfree_thresh: 0.5\n",
       ":6: ", "free_thresh <= occupied_thresh"},
      {"raw", "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nmode: raw\n" + good_tail,
       ":4: ", "\"raw\" is not supported"},
      {"mode", "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nmode: fancy\n" + good_tail,
       ":4: ", "\"fancy\""},
      {"map_type",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\n" + good_tail + "map_type: octomap\n",
       ":7: ", "'map_type': expected \"occupancy\""},
      {"map_type_list",
       "image: a.pgm\nresolution: 1\norigin: [0,0,0]\n" + good_tail + "map_type: [occupancy]\n",
       ":7: ", "found a sequence"},
      {"no_image", "image: nope.pgm\nresolution: 1\norigin: [0,0,0]\n" + good_tail,
       ":1: ", "no such file"},
      {"image_list", "image: [a]\nresolution: 1\norigin: [0,0,0]\n" + good_tail,
       ":1: ", "image file name"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(std::string(c.name) + ".yaml", c.text);
    const std::string msg = formatError([&] { loadRosMap(path); });
    EXPECT_CONTAINS(msg, path + c.where);
    EXPECT_CONTAINS(msg, c.what);
  }
  const std::string absent = (dir_ / "absent.yaml").string();
  EXPECT_CONTAINS(formatError([&] { loadRosMap(absent); }), absent + ": cannot open");
}

TEST_F(MapFiles, PgmMalformed) {
  struct Case {
    const char* name;
    std::string pgm;
    const char* where;  // appended to the image path
    const char* what;
  };
  std::string png = "\x89PNG\r\n\x1a\n";
  const Case cases[] = {
      {"empty", "", ":1: ", "empty file"},
      {"png", png, ":1: ", "PNG"},
      {"ppm", "P6\n1 1\n255\nabc", ":1: ", "\"P6\""},
      {"no_width", "P5\n# only a comment\n", ":3: ", "the width in the header, found end of file"},
      {"bad_width", "P5\nten 10\n255\n", ":2: ", "the width (a decimal number)"},
      {"zero_height", "P5\n10 0\n255\n", ":2: ", "the height in 1..1048576, found 0"},
      {"maxval", "P5\n1 1\n70000\n\x01", ":3: ", "the maxval in 1..65535, found 70000"},
      {"glued", "P5\n1 1\n255x", ":3: ", "whitespace after the maxval"},
      {"truncated", pgmP5({1, 2, 3}, 2, 2, 255), ": byte ", "truncated pixel data"},
      {"truncated16", pgmP5({1, 2, 3}, 2, 2, 1000), ": byte ", "pixel (1, 1)"},
      {"trailing", pgmP5({1, 2, 3, 4, 5}, 2, 2, 255), ": byte ", "1 more bytes"},
      {"over_maxval", pgmP5({1, 2, 3, 200}, 2, 2, 100), ": byte ", "found 200"},
      {"over16", pgmP5({1, 2, 3, 1001}, 2, 2, 1000), ": byte ", "pixel (1, 1)"},
      {"p2_short", "P2\n2 2\n255\n1 2\n3\n", ":6: ", "found end of file after 3"},
      {"p2_text", "P2\n2 2\n255\n1 2\n3 x\n", ":5: ", "'x'"},
      {"p2_over", "P2\n2 2\n9\n1 2\n3 10\n", ":5: ", "pixel (1, 1) in file order"},
      {"p2_extra", "P2\n2 2\n9\n1 2\n3 4\n5\n", ":6: ", "end of the file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string image = write(std::string(c.name) + ".pgm", c.pgm);
    const std::string y = yaml(std::string(c.name) + ".yaml", std::string(c.name) + ".pgm");
    const std::string msg = formatError([&] { loadRosMap(y); });
    EXPECT_CONTAINS(msg, image + c.where);
    EXPECT_CONTAINS(msg, c.what);
    EXPECT_CONTAINS(msg, "(the image of " + y + ")");
  }
}

// --- PPM ----------------------------------------------------------------------

TEST_F(MapFiles, PpmMarkersAndColours) {
  // 3x2, maxval 15: black, pure red, red again / dark red (14,0,0), pure
  // green, white. Only (0,0,0) is an obstacle; the first red in file order
  // wins.
  const std::string path = write("m.ppm",
                                 "P3\n# maze\n3 2\n15\n"
                                 "0 0 0   15 0 0   14 0 0\n"
                                 "15 0 0  0 15 0   15 15 15\n");
  const PpmMaze maze = loadOmplPpm(path);
  ASSERT_EQ(maze.map.width(), 3);
  ASSERT_EQ(maze.map.height(), 2);
  EXPECT_EQ(maze.map.occupiedCount(), 1);
  EXPECT_TRUE(maze.map.occupied(0, 1));  // top-left pixel
  EXPECT_EQ(maze.start, (GridCell{1, 1}));
  EXPECT_EQ(maze.start_pixels, 2);
  EXPECT_EQ(maze.goal, (GridCell{1, 0}));
  EXPECT_EQ(maze.goal_pixels, 1);

  // The same image as P6 gives the same result.
  std::string p6 = "P6\n3 2\n15\n";
  for (int v : {0, 0, 0, 15, 0, 0, 14, 0, 0, 15, 0, 0, 0, 15, 0, 15, 15, 15})
    p6 += static_cast<char>(v);
  const PpmMaze binary = loadOmplPpm(write("m6.ppm", p6));
  EXPECT_EQ(binary.map.toRows(), maze.map.toRows());
  EXPECT_EQ(binary.start, maze.start);
  EXPECT_EQ(binary.goal, maze.goal);

  // No markers: both absent.
  const PpmMaze plain = loadOmplPpm(write("n.ppm", "P3 1 1 255 255 255 255\n"));
  EXPECT_FALSE(plain.start.has_value());
  EXPECT_FALSE(plain.goal.has_value());
  EXPECT_EQ(plain.start_pixels, 0);
}

TEST_F(MapFiles, PpmMalformed) {
  const std::string pgm = write("gray.ppm", "P5\n1 1\n255\n\x01");
  EXPECT_CONTAINS(formatError([&] { loadOmplPpm(pgm); }), pgm + ":1: expected a PPM image");
  const std::string truncated = write("t.ppm", std::string("P6\n2 1\n255\n\x01\x02\x03\x04", 15));
  const std::string msg = formatError([&] { loadOmplPpm(truncated); });
  EXPECT_CONTAINS(msg, truncated + ": byte 15 (pixel (1, 0) in file order)");
  EXPECT_CONTAINS(msg, "needs 6 bytes");
  const std::string p3 = write("p3.ppm", "P3\n1 1\n255\n1 2\n");
  EXPECT_CONTAINS(formatError([&] { loadOmplPpm(p3); }), p3 + ":5: ");
}

// --- OMPL text grid -----------------------------------------------------------

TEST_F(MapFiles, OmplTextGridIsIndexedByLineThenValue) {
  // W = 3 lines of H = 2 values; line i value j is cell (i, j).
  const std::string path = write("g.txt",
                                 "start(cells): 0 0\n"
                                 "discretization(cells): 3 2\n"
                                 "\n"
                                 "environment:\n"
                                 "0 1\n"
                                 "0 0\n"
                                 "1 0\n\n");
  const OmplTextGrid g = loadOmplTextGrid(path);
  ASSERT_EQ(g.map.width(), 3);
  ASSERT_EQ(g.map.height(), 2);
  EXPECT_TRUE(g.map.occupied(0, 1));
  EXPECT_TRUE(g.map.occupied(2, 0));
  EXPECT_EQ(g.map.occupiedCount(), 2);
  EXPECT_EQ(g.start, (GridCell{0, 0}));
  EXPECT_FALSE(g.goal.has_value());
}

TEST_F(MapFiles, OmplTextGridIgnoresLineBreaks) {
  // W = 3, H = 2: the six values in any line layout give the same grid
  // (OMPL's stream order), value k = cell (k / 2, k % 2).
  const std::string head = "discretization(cells): 3 2\nenvironment:\n";
  const GridMap by_lines = loadOmplTextGrid(write("l.txt", head + "0 1\n0 0\n1 0\n")).map;
  const GridMap one_line = loadOmplTextGrid(write("o.txt", head + "0 1 0 0 1 0\n")).map;
  const GridMap ragged = loadOmplTextGrid(write("r.txt", head + "0\n1 0 0\n\n1\n0\n")).map;
  for (const GridMap* m : {&one_line, &ragged}) {
    EXPECT_EQ(m->toRows(), by_lines.toRows());
    EXPECT_TRUE(m->occupied(0, 1));
    EXPECT_TRUE(m->occupied(2, 0));
    EXPECT_EQ(m->occupiedCount(), 2);
  }
}

TEST_F(MapFiles, OmplTextGridMalformed) {
  const std::string head = "discretization(cells): 2 3\nstart(cells): 0 0\nend(cells): 1 2\n";
  struct Case {
    const char* name;
    std::string text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"empty", "", ":1: ", "environment:"},
      {"no_size", "start(cells): 0 0\nenvironment:\n0 0\n", ":2: ", "discretization"},
      {"unknown", "size: 2 3\n", ":1: ", "expected one of"},
      {"size_text", "discretization(cells): 2 x\n", ":1: ", "two integers"},
      {"size_zero", "discretization(cells): 0 3\n", ":1: ", "grid size"},
      {"dup", head + "start(cells): 1 1\n", ":4: ", "first given on line 2"},
      {"start_out", "discretization(cells): 2 3\nstart(cells): 2 0\nenvironment:\n",
       ":2: ", "start (2, 0) is outside the 2x3 grid"},
      {"goal_out", "discretization(cells): 2 3\nend(cells): 0 3\nenvironment:\n", ":2: ", "end"},
      {"env_extra", head + "environment: 0\n", ":4: ", "alone"},
      {"count", head + "environment:\n0 0 0\n0 0\n", ":7: ", "found end of file after 5"},
      {"value", head + "environment:\n0 0 0\n0 2 0\n", ":6: ", "grid value 5 of 6 (cell (1, 1))"},
      {"few", head + "environment:\n0 0 0\n", ":6: ", "found end of file after 3"},
      {"extra", head + "environment:\n0 0 0\n0 0 0\n1\n", ":7: ", "end of the file"},
      {"extra_same_line", head + "environment:\n0 0 0 0 0 0 1\n", ":5: ", "found \"1\""},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(std::string(c.name) + ".txt", c.text);
    const std::string msg = formatError([&] { loadOmplTextGrid(path); });
    EXPECT_CONTAINS(msg, path + c.where);
    EXPECT_CONTAINS(msg, c.what);
  }
}

// Why hybrid mode turns in place (docs/ompl-bridge.md): under the paper's
// motion model (three actions, each moving one cell, 45° turns) and no corner
// cutting, many MovingAI rows cannot be driven at all, from the heading toward
// the goal (grid_env's start) or even from the best of the 8 headings.
TEST(MovingAiScenario, ThreeActionModelCannotDriveManyRoomAndMazeRows) {
  struct Expected {
    const char* name;
    int rows, from_toward, from_best;
  };
  for (const Expected& e :
       {Expected{"room-32-32-4", 341, 186, 271}, Expected{"maze-32-32-2", 333, 170, 300},
        Expected{"random-32-32-10", 461, 432, 461}, Expected{"empty-32-32", 512, 512, 512}}) {
    const std::string base = kData + "/movingai/" + e.name;
    const GridMap map = loadMovingAiMap(base + ".map");
    const auto rows = loadMovingAiScenario(base + "-random-1.scen", map);
    int toward = 0, best = 0;
    for (const auto& r : rows) {
      const int h = grid::headingToward(r.start, r.goal);
      toward +=
          grid::motionModelMinSteps(map, {r.start.x, r.start.y, h}, r.goal, CornerCutting::Forbid)
              .has_value();
      bool any = false;
      for (int k = 0; k < grid::kHeadings && !any; ++k)
        any =
            grid::motionModelMinSteps(map, {r.start.x, r.start.y, k}, r.goal, CornerCutting::Forbid)
                .has_value();
      best += any;
    }
    EXPECT_EQ(static_cast<int>(rows.size()), e.rows) << e.name;
    EXPECT_EQ(toward, e.from_toward) << e.name;
    EXPECT_EQ(best, e.from_best) << e.name;
  }
}

// The ceiling of the purely local policy with turning in place
// (actions: paper3_plus_spin, docs/beyond-the-paper.md): every row of the
// room and maze maps can be driven from the heading toward the goal, and the
// optimum is MovingAI's octile length (a spin costs no length).
TEST(MovingAiScenario, TurningInPlaceCanDriveEveryRoomAndMazeRowOptimally) {
  for (const char* name : {"room-32-32-4", "maze-32-32-2"}) {
    const std::string base = kData + "/movingai/" + name;
    const GridMap map = loadMovingAiMap(base + ".map");
    const auto rows = loadMovingAiScenario(base + "-random-1.scen", map);
    int drivable = 0;
    for (const auto& r : rows) {
      const GridPose start{r.start.x, r.start.y, grid::headingToward(r.start, r.goal)};
      const auto length = grid::motionModelOptimalLength(map, start, r.goal, CornerCutting::Forbid,
                                                         ActionSet::Paper3PlusSpin);
      if (!length) continue;
      ++drivable;
      EXPECT_NEAR(*length, r.optimal_length, 1e-6) << name;
    }
    EXPECT_EQ(drivable, static_cast<int>(rows.size())) << name;
  }
}

}  // namespace
}  // namespace qplan::maps
