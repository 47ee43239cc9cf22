// OMPL's maze images (PPM) and text grids (ompl/resources/*.txt).
#include "qplan/maps/map_files.hpp"

#include <string_view>

#include "map_file_common.hpp"

namespace qplan::maps {

using namespace detail;

// -------------------------------------------------------------- OMPL mazes --

PpmMaze loadOmplPpm(const std::string& path) {
  const Pnm pnm = readPnm(path, "PPM", '3', '6', 3);
  PpmMaze maze;
  maze.map = GridMap(pnm.width, pnm.height);
  const unsigned top = static_cast<unsigned>(pnm.maxval);
  for (int r = 0; r < pnm.height; ++r)
    for (int c = 0; c < pnm.width; ++c) {
      const std::size_t at = (static_cast<std::size_t>(r) * pnm.width + c) * 3;
      const unsigned red = pnm.samples[at], green = pnm.samples[at + 1], blue = pnm.samples[at + 2];
      const GridCell cell{c, pnm.height - 1 - r};
      if (red == 0 && green == 0 && blue == 0) {
        maze.map.setOccupied(cell.x, cell.y, true);
      } else if (red == top && green == 0 && blue == 0) {
        if (maze.start_pixels++ == 0) maze.start = cell;
      } else if (red == 0 && green == top && blue == 0) {
        if (maze.goal_pixels++ == 0) maze.goal = cell;
      }
    }
  return maze;
}

OmplTextGrid loadOmplTextGrid(const std::string& path) {
  const std::string data = readWholeFile(path, "OMPL text grid");
  const std::vector<std::string_view> lines = splitLines(data);
  const std::string keys =
      "\"discretization(cells):\", \"start(cells):\", \"end(cells):\" or \"environment:\"";
  long long width = 0, height = 0;
  long long size_line = 0, start_line = 0, goal_line = 0, env_line = 0;
  long long start[2] = {}, goal[2] = {};
  std::size_t index = 0;
  for (; index < lines.size(); ++index) {
    const long long line = static_cast<long long>(index) + 1;
    const auto tokens = splitWhitespace(lines[index]);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "environment:") {
      if (tokens.size() != 1)
        fail(path, line,
             "expected \"environment:\" alone on its line, found " + show(lines[index]));
      env_line = line;
      ++index;
      break;
    }
    long long* target = nullptr;
    long long* seen = nullptr;
    std::string form;
    if (key == "discretization(cells):") {
      form = "discretization(cells): <width> <height>";
      seen = &size_line;
    } else if (key == "start(cells):") {
      form = "start(cells): <x> <y>";
      target = start;
      seen = &start_line;
    } else if (key == "end(cells):") {
      form = "end(cells): <x> <y>";
      target = goal;
      seen = &goal_line;
    } else {
      fail(path, line, "expected one of " + keys + ", found " + show(lines[index]));
    }
    if (*seen != 0)
      fail(path, line,
           "duplicate " + show(key) + " (first given on line " + std::to_string(*seen) + ")");
    long long values[2] = {};
    if (tokens.size() != 3 || !parseInt(tokens[1], values[0]) || !parseInt(tokens[2], values[1]))
      fail(path, line, "expected \"" + form + "\" with two integers, found " + show(lines[index]));
    *seen = line;
    if (target) {
      target[0] = values[0];
      target[1] = values[1];
    } else {
      width = values[0];
      height = values[1];
      if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide ||
          width * height > kMaxCells)
        fail(path, line,
             "expected a grid size of 1.." + std::to_string(kMaxSide) +
                 " cells a side and at most " + std::to_string(kMaxCells) + " cells, found " +
                 sizeText(width, height));
    }
  }
  if (env_line == 0)
    fail(path, static_cast<long long>(lines.size()) + 1,
         "expected an \"environment:\" line before the grid, found end of file");
  if (size_line == 0)
    fail(path, env_line,
         "expected \"discretization(cells): <width> <height>\" before \"environment:\"");
  for (int k = 0; k < 2; ++k) {
    const long long* p = k == 0 ? start : goal;
    const long long at = k == 0 ? start_line : goal_line;
    if (at != 0 && (p[0] < 0 || p[0] >= width || p[1] < 0 || p[1] >= height))
      fail(path, at,
           std::string(k == 0 ? "start" : "end") + " (" + std::to_string(p[0]) + ", " +
               std::to_string(p[1]) + ") is outside the " + sizeText(width, height) + " grid");
  }

  // OMPL reads the W x H values in stream order, whatever the line breaks:
  // value k (0-based) is grid[k / H][k % H], i.e. cell (x = k / H, y = k % H).
  // Stored in that order and grown value by value, never sized from the
  // header: a short file claiming a huge grid must not allocate (and zero)
  // memory for cells it does not hold.
  const long long total = width * height;
  const auto cellText = [height](long long k) {
    return "(" + std::to_string(k / height) + ", " + std::to_string(k % height) + ")";
  };
  std::vector<std::uint8_t> blocked;
  for (; index < lines.size(); ++index) {
    const long long line = static_cast<long long>(index) + 1;
    for (const std::string_view v : splitWhitespace(lines[index])) {
      const long long k = static_cast<long long>(blocked.size());
      if (k == total)
        fail(path, line,
             "expected the end of the file after the " + std::to_string(total) +
                 " grid values (discretization width x height), found " + show(v));
      if (v != "0" && v != "1")
        fail(path, line,
             "grid value " + std::to_string(k + 1) + " of " + std::to_string(total) + " (cell " +
                 cellText(k) + "): expected 0 (free) or 1 (obstacle), found " + show(v));
      blocked.push_back(v == "1" ? 1 : 0);
    }
  }
  if (static_cast<long long>(blocked.size()) < total)
    fail(path, static_cast<long long>(lines.size()) + 1,
         "expected " + std::to_string(total) + " grid values (discretization width " +
             std::to_string(width) + " x height " + std::to_string(height) +
             ", read in stream order as OMPL does), found end of file after " +
             std::to_string(blocked.size()));

  OmplTextGrid out;
  out.map = GridMap(static_cast<int>(width), static_cast<int>(height));
  for (int y = 0; y < out.map.height(); ++y)
    for (int cx = 0; cx < out.map.width(); ++cx)
      if (blocked[static_cast<std::size_t>(cx) * out.map.height() + y])
        out.map.setOccupied(cx, y, true);
  if (start_line) out.start = GridCell{static_cast<int>(start[0]), static_cast<int>(start[1])};
  if (goal_line) out.goal = GridCell{static_cast<int>(goal[0]), static_cast<int>(goal[1])};
  return out;
}

}  // namespace qplan::maps
