#pragma once
// Loaders for real map files: MovingAI benchmark .map/.scen, ROS map_server
// YAML + PGM, OMPL maze PPM images and OMPL's 2D text grid (docs/plan.md,
// "Maps and coordinates").
//
// Frames. Every loader returns a GridMap in qplan's frame: x right, y UP, so
// cell (x, y) covers [x, x+1) x [y, y+1) in cell units, i.e.
// origin + [x, x+1)·resolution by origin + [y, y+1)·resolution in the world.
// The row formats (MovingAI, PGM, PPM) store their first row at the TOP of the
// map, so their row r becomes GridMap row y = height - 1 - r (a vertical flip;
// columns are kept: file column c is x = c). OMPL's text grid is not flipped
// (see loadOmplTextGrid).
//
// Errors. Every loader either returns a complete result or throws
// qplan::FileFormatError; it never returns half a map. The message reads
// "<path>:<line>: <what was expected>, <what was found>" for text data, and
// "<path>: byte <offset> (pixel (<column>, <row>) in file order): ..." for
// binary image data; "<path>: ..." when no position makes sense (missing
// file, wrong size). Grids are limited to 2^28 cells and 2^20 cells a side.
#include <optional>
#include <string>
#include <vector>

#include "qplan/grid/grid_map.hpp"

namespace qplan::maps {

// ---------------------------------------------------------------- MovingAI --

/// MovingAI (x, y) — x the column, y the row counted from the TOP row 0 — to
/// qplan's y-up cell: {x, map_height - 1 - y}. No bounds check.
inline GridCell movingAiToGridCell(int x, int y, int map_height) {
  return {x, map_height - 1 - y};
}
/// Inverse of movingAiToGridCell: the returned GridCell holds MovingAI's
/// (x, y-down) coordinates. The flip is its own inverse. No bounds check.
inline GridCell gridCellToMovingAi(GridCell cell, int map_height) {
  return {cell.x, map_height - 1 - cell.y};
}

/// Characters of a MovingAI .map that qplan treats as free; every other
/// character of kMovingAiBlocked is occupied, anything else is an error.
///   '.' ground, 'G' ground: free.
///   'S' swamp: free (passable in the benchmark format).
///   '@', 'O' out of bounds, 'T' trees: occupied.
///   'W' water: occupied. The format says water "cannot be entered from land";
///   a qplan robot is a land robot and a binary grid cannot express
///   "traversable only from water", so water is an obstacle.
inline constexpr const char* kMovingAiFree = ".GS";
inline constexpr const char* kMovingAiBlocked = "@OTW";

/// Reads a MovingAI .map: exactly the four header lines "type octile",
/// "height H", "width W", "map", then H rows of W characters from the set
/// above. CRLF line ends are accepted; trailing blank lines are allowed,
/// anything else after the H rows is an error. Resolution 1, origin (0, 0).
GridMap loadMovingAiMap(const std::string& path);

/// One row of a MovingAI .scen, start and goal already in qplan's y-up frame
/// (movingAiToGridCell with the row's own height).
struct ScenarioEntry {
  int bucket = 0;
  std::string map;  // the map field as written (a file name, maybe with folders)
  int width = 0;
  int height = 0;
  GridCell start;
  GridCell goal;
  double optimal_length = 0.0;  // octile, √2 diagonals, no corner cutting
  int line = 0;                 // 1-based line in the .scen file
};

/// Reads a MovingAI .scen: first line "version 1" (or "version 1.0"), then one
/// row per line with nine tab-separated fields (whitespace-separated if the
/// line has no tab): bucket, map, width, height, start x, start y, goal x,
/// goal y, optimal length. Blank lines are skipped. Checks: integers where
/// integers belong, bucket >= 0, width/height > 0, start and goal inside the
/// row's width x height, length finite and >= 0. The bucket is returned as
/// written (the benchmark's convention bucket = floor(length / 4) is not
/// enforced).
std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path);

/// What loadMovingAiScenario(path, map, ...) does with a row whose optimal
/// length disagrees with the map: stop (FileFormatError), or report it in
/// `warnings` and drop the row.
enum class ScenarioCheck { Error, Warn };

/// Tolerance of the length check: MovingAI prints lengths with 8 decimals;
/// two different octile lengths a + b·√2 on maps below ~5000 cells a side
/// differ by far more.
inline constexpr double kScenarioLengthTolerance = 1e-4;

/// As above, and also checks every row against `map`: the row's width and
/// height must equal the map's, start and goal must be free cells (these
/// always throw), and the row's optimal length must equal
/// octileShortestPath(map, start, goal) (no corner cutting) within
/// kScenarioLengthTolerance; a start equal to its goal and an unreachable
/// goal fail that check too. A row failing the length check throws a
/// FileFormatError naming the file, the line, both lengths and the fix under
/// ScenarioCheck::Error; under ScenarioCheck::Warn it is left out of the
/// result and its message ("path:line: ...") appended to `*warnings`.
std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path, const GridMap& map,
                                                ScenarioCheck check = ScenarioCheck::Error,
                                                std::vector<std::string>* warnings = nullptr);

/// Length of the shortest 8-connected path from `start` to `goal` with step
/// costs 1 (axis) and √2 (diagonal) — the metric of MovingAI's optimal
/// lengths. With CornerCutting::Forbid (MovingAI's rule) a diagonal step needs
/// both orthogonal neighbours free. 0 when start == goal; nullopt when either
/// end is occupied / off the map or the goal is unreachable. grid::octileSearch
/// without a heuristic (Dijkstra).
std::optional<double> octileShortestPath(const GridMap& map, GridCell start, GridCell goal,
                                         CornerCutting rule = CornerCutting::Forbid);

// --------------------------------------------------------- ROS map_server --

enum class RosMapMode { Trinary, Scale };

/// The map_server YAML as read and checked.
struct RosMapYaml {
  std::string image;       // as written in the YAML
  std::string image_path;  // resolved: relative paths are relative to the YAML's folder
  double resolution = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  RosMapMode mode = RosMapMode::Trinary;
};

/// Reads and checks a map_server YAML. Required keys: image, resolution (> 0),
/// origin ([x, y, yaw], yaw must be 0: GridMap is axis-aligned), negate (0, 1,
/// true or false), occupied_thresh and free_thresh (in [0, 1], free_thresh <=
/// occupied_thresh). Optional: mode, "trinary" (default) or "scale"; "raw" is
/// rejected (its pixels are occupancy values, not colours, which a binary grid
/// has no use for); map_type (nav2_map_server's), "occupancy" only: any other
/// type (nav2's 3-D, elevation or point-cloud maps) is no occupancy image and
/// is rejected naming the line. Unknown or duplicate keys are errors.
RosMapYaml loadRosMapYaml(const std::string& yaml_path);

/// Free / occupied / unknown, map_server's rule: p = (maxval - v) / maxval
/// (v / maxval with negate), occupied if p > occupied_thresh, free if
/// p < free_thresh, otherwise unknown. For 8-bit images that is exactly
/// map_server's p = (255 - v) / 255.
enum class RosCell { Free, Occupied, Unknown };
RosCell classifyRosPixel(int value, int maxval, const RosMapYaml& yaml);

/// Loads the YAML and its PGM image (P5 binary or P2 plain, maxval 1..65535,
/// 16-bit samples big-endian as Netpbm specifies, comments allowed in the
/// header). The image must be exactly width x height samples. Cells are
/// classified with classifyRosPixel; Unknown cells are occupied when
/// `unknown_is_occupied` (the default), free otherwise. In "scale" mode the
/// cells between the thresholds (map_server's intermediate costs) count as
/// Unknown too, so trinary and scale give the same grid. PGM row 0 is the top
/// of the map. GridMap resolution and origin (x, y) come from the YAML, so the
/// YAML origin is the lower-left corner of cell (0, 0).
GridMap loadRosMap(const std::string& yaml_path, bool unknown_is_occupied = true);

// ------------------------------------------------------------- OMPL mazes --

/// An OMPL maze image: the grid and its start/goal markers, if present.
struct PpmMaze {
  GridMap map;
  std::optional<GridCell> start;  // first pure-red pixel in file order (top row first)
  std::optional<GridCell> goal;   // first pure-green pixel in file order
  int start_pixels = 0;           // how many pure-red pixels there are
  int goal_pixels = 0;            // how many pure-green pixels there are
};

/// Reads a PPM (P6 binary or P3 plain, maxval 1..65535): one cell per pixel,
/// pure black (0, 0, 0) is occupied, every other colour is free. Pure red
/// (maxval, 0, 0) marks the start and pure green (0, maxval, 0) the goal; the
/// marker pixels themselves are free. With several marker pixels of a colour
/// the first in file order (top row first, left to right) is returned and
/// start_pixels / goal_pixels tell how many there were. Image row 0 is the top.
/// Resolution 1, origin (0, 0).
PpmMaze loadOmplPpm(const std::string& path);

/// OMPL's 2D text grid (tests/resources/env1.txt) with its start and goal.
struct OmplTextGrid {
  GridMap map;
  std::optional<GridCell> start;
  std::optional<GridCell> goal;
};

/// Reads OMPL's text grid, as OMPL's tests/resources/environment2D.h reads it:
///   discretization(cells): W H
///   start(cells): X Y          (optional)
///   end(cells): X Y            (optional)
///   environment:
/// followed by W x H values, 0 = free and 1 = obstacle, read in stream order
/// whatever the line breaks (as OMPL's `>>` loop reads them): value k is
/// OMPL's grid[k / H][k % H]. env1.txt writes W lines of H values; OMPL's
/// env2.txt (W = 100, H = 1200) writes 1200 lines of 100, and both read alike.
/// OMPL's validity checker tests grid[x][y], so qplan keeps OMPL's
/// coordinates: GridMap width W, height H, cell (x = k / H, y = k % H) (for
/// env1's layout: line i value j is cell (i, j)), and start/end unchanged.
/// (Printed with GridMap::toRows(), env1's map is the transpose of the file's
/// text.) The header lines may come in any order before "environment:", each
/// at most once; start and end must lie on the map. Values other than 0 and 1,
/// fewer or more than W x H values are errors naming the line and the value's
/// index and cell. Resolution 1, origin (0, 0).
OmplTextGrid loadOmplTextGrid(const std::string& path);

// ---------------------------------------------------------------- dispatch --

/// The map formats loadMapFile reads, told apart by the file's extension.
enum class MapFormat { MovingAi, RosMapServer, OmplPpm, OmplTextGrid };
/// "MovingAI .map", "ROS map_server YAML", "OMPL maze PPM", "OMPL text grid".
const char* toString(MapFormat format);
/// By extension (case-insensitive): .map MovingAi, .yaml/.yml RosMapServer,
/// .ppm OmplPpm, .txt OmplTextGrid; nullopt for anything else. Reads nothing.
std::optional<MapFormat> mapFormatByExtension(const std::string& path);
/// mapFormatByExtension, or loadMapFile's FileFormatError for any other
/// extension (naming the supported ones, with a hint for .pgm and .scen).
MapFormat mapFormatOf(const std::string& path);

/// By extension (mapFormatOf): .map → loadMovingAiMap, .yaml/.yml →
/// loadRosMap(path, unknown_is_occupied), .ppm → loadOmplPpm(path).map,
/// .txt → loadOmplTextGrid(path).map. Anything else (including a bare .pgm,
/// which needs its YAML, and a .scen) is a FileFormatError naming the
/// supported extensions.
GridMap loadMapFile(const std::string& path, bool unknown_is_occupied = true);

}  // namespace qplan::maps
