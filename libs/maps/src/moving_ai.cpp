// MovingAI benchmark maps (.map) and scenarios (.scen), and the octile
// shortest path their optimal lengths are measured with.
#include "qplan/maps/map_files.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

#include "qplan/grid/octile_search.hpp"

#include "map_file_common.hpp"

namespace qplan::maps {

using namespace detail;

// --------------------------------------------------------------- MovingAI --

GridMap loadMovingAiMap(const std::string& path) {
  const std::string data = readWholeFile(path, "MovingAI map");
  const std::vector<std::string_view> lines = splitLines(data);

  // Header line `index` (0-based) must be "<keyword>" or "<keyword> <value>".
  auto headerLine = [&](std::size_t index, const std::string& expected) {
    if (index >= lines.size())
      fail(path, static_cast<long long>(index) + 1,
           "expected the header line \"" + expected + "\", found end of file");
    return splitWhitespace(lines[index]);
  };
  auto headerFail = [&](std::size_t index, const std::string& expected) {
    fail(path, static_cast<long long>(index) + 1,
         "expected the header line \"" + expected + "\", found " + show(lines[index]));
  };
  {
    const auto tokens = headerLine(0, "type octile");
    if (tokens.size() != 2 || tokens[0] != "type") headerFail(0, "type octile");
    if (tokens[1] != "octile")
      fail(path, 1,
           "expected map type \"octile\" (the only MovingAI grid type), found " + show(tokens[1]));
  }
  long long size[2] = {0, 0};  // height, width
  const char* keys[2] = {"height", "width"};
  for (int k = 0; k < 2; ++k) {
    const std::string expected = std::string(keys[k]) + " <" + (k == 0 ? "rows" : "columns") + ">";
    const auto tokens = headerLine(1 + k, expected);
    if (tokens.size() != 2 || tokens[0] != keys[k]) headerFail(1 + k, expected);
    if (!parseInt(tokens[1], size[k]) || size[k] < 1 || size[k] > kMaxSide)
      fail(path, 2 + k,
           std::string("expected the ") + keys[k] + " as an integer in 1.." +
               std::to_string(kMaxSide) + ", found " + show(tokens[1]));
  }
  const long long height = size[0], width = size[1];
  if (width * height > kMaxCells)
    fail(path, 3,
         "a " + sizeText(width, height) + " map exceeds the limit of " + std::to_string(kMaxCells) +
             " cells");
  {
    const auto tokens = headerLine(3, "map");
    if (tokens.size() != 1 || tokens[0] != "map") headerFail(3, "map");
  }

  // Rows, file row 0 (the top) first; checked completely before the GridMap exists.
  // Grown row by row, never sized from the header: a 60-byte file claiming
  // 16384x16384 must not allocate (and zero) 256 MB before its rows are read.
  std::vector<std::uint8_t> blocked;
  for (long long r = 0; r < height; ++r) {
    const std::size_t index = static_cast<std::size_t>(4 + r);
    const long long line = static_cast<long long>(index) + 1;
    if (index >= lines.size())
      fail(path, line,
           "expected " + std::to_string(height) +
               " map rows (the header's height), found end of "
               "file after " +
               std::to_string(r));
    const std::string_view row = lines[index];
    if (static_cast<long long>(row.size()) != width)
      fail(path, line,
           "expected a map row of " + std::to_string(width) +
               " characters (the header's width), "
               "found " +
               std::to_string(row.size()) + ": " + show(row));
    for (long long c = 0; c < width; ++c) {
      const char ch = row[static_cast<std::size_t>(c)];
      const bool is_free = ch != '\0' && std::strchr(kMovingAiFree, ch) != nullptr;
      const bool is_blocked = ch != '\0' && std::strchr(kMovingAiBlocked, ch) != nullptr;
      if (!is_free && !is_blocked)
        fail(path, line,
             "column " + std::to_string(c) + ": expected a terrain character (free \"" +
                 kMovingAiFree + "\", blocked \"" + kMovingAiBlocked + "\"), found " +
                 showChar(ch));
      blocked.push_back(is_blocked ? 1 : 0);  // index r * width + c
    }
  }
  for (std::size_t index = static_cast<std::size_t>(4 + height); index < lines.size(); ++index)
    if (!trim(lines[index]).empty())
      fail(path, static_cast<long long>(index) + 1,
           "expected the end of the file after the " + std::to_string(height) +
               " map rows (the header's height), found " + show(lines[index]));

  GridMap map(static_cast<int>(width), static_cast<int>(height));
  for (int r = 0; r < map.height(); ++r)
    for (int c = 0; c < map.width(); ++c)
      if (blocked[static_cast<std::size_t>(r) * map.width() + c]) {
        const GridCell cell = movingAiToGridCell(c, r, map.height());
        map.setOccupied(cell.x, cell.y, true);
      }
  return map;
}

namespace {

/// The row's stated optimal length against the map's octile shortest path;
/// an empty string when they agree.
std::string lengthProblem(const ScenarioEntry& e, const GridMap& map) {
  if (e.start == e.goal)
    return "start and goal are the same cell: a scenario row needs two distinct cells";
  const auto actual = octileShortestPath(map, e.start, e.goal);
  char stated[64];
  std::snprintf(stated, sizeof stated, "%.8f", e.optimal_length);
  if (!actual)
    return std::string(
               "the goal cannot be reached from the start on this map (no corner "
               "cutting), but the row states an optimal length of ") +
           stated + "; is the row written for another map of the same size?";
  if (std::fabs(*actual - e.optimal_length) <= kScenarioLengthTolerance) return {};
  char computed[64];
  std::snprintf(computed, sizeof computed, "%.8f", *actual);
  return std::string("field 9 (optimal length) is ") + stated +
         ", but the shortest path on this map (8-connected, diagonals sqrt(2), no corner "
         "cutting) is " +
         computed +
         "; fix the length (or the map), or set the bench's scenario_check: warn to "
         "skip such rows";
}

std::vector<ScenarioEntry> parseScenario(const std::string& path, const GridMap* map,
                                         ScenarioCheck check, std::vector<std::string>* warnings) {
  const std::string data = readWholeFile(path, "MovingAI scenario");
  const std::vector<std::string_view> lines = splitLines(data);
  if (lines.empty()) fail(path, 1, "expected \"version 1\", found end of file");
  {
    const auto tokens = splitWhitespace(lines[0]);
    if (tokens.size() != 2 || tokens[0] != "version" || (tokens[1] != "1" && tokens[1] != "1.0"))
      fail(path, 1, "expected \"version 1\", found " + show(lines[0]));
  }
  static const char* kFields[9] = {"bucket",  "map",    "width",  "height",        "start x",
                                   "start y", "goal x", "goal y", "optimal length"};
  std::vector<ScenarioEntry> entries;
  for (std::size_t index = 1; index < lines.size(); ++index) {
    const long long line = static_cast<long long>(index) + 1;
    const std::string_view text = trim(lines[index]);
    if (text.empty()) continue;
    const bool tabs = text.find('\t') != std::string_view::npos;
    const std::vector<std::string_view> fields = tabs ? splitOn(text, '\t') : splitWhitespace(text);
    if (fields.size() != 9)
      fail(path, line,
           std::string("expected 9 ") + (tabs ? "tab-separated" : "whitespace-separated") +
               " fields (bucket, map, width, height, start x, start y, goal x, goal y, optimal "
               "length), found " +
               std::to_string(fields.size()));
    long long ints[9] = {};
    for (int f : {0, 2, 3, 4, 5, 6, 7}) {
      const std::string_view field = trim(fields[static_cast<std::size_t>(f)]);
      if (!parseInt(field, ints[f]) || ints[f] < std::numeric_limits<int>::min() ||
          ints[f] > std::numeric_limits<int>::max())
        fail(path, line,
             "field " + std::to_string(f + 1) + " (" + kFields[f] +
                 "): expected an integer, found " + show(field));
    }
    ScenarioEntry e;
    e.line = static_cast<int>(line);
    e.map = std::string(trim(fields[1]));
    if (e.map.empty()) fail(path, line, "field 2 (map): expected a map name, found nothing");
    if (ints[0] < 0)
      fail(path, line,
           "field 1 (bucket): expected a bucket >= 0, found " + std::to_string(ints[0]));
    for (int f : {2, 3})
      if (ints[f] < 1 || ints[f] > kMaxSide)
        fail(path, line,
             "field " + std::to_string(f + 1) + " (" + kFields[f] + "): expected 1.." +
                 std::to_string(kMaxSide) + ", found " + std::to_string(ints[f]));
    e.bucket = static_cast<int>(ints[0]);
    e.width = static_cast<int>(ints[2]);
    e.height = static_cast<int>(ints[3]);
    for (int f : {4, 6}) {
      const char* what = f == 4 ? "start" : "goal";
      if (ints[f] < 0 || ints[f] >= e.width || ints[f + 1] < 0 || ints[f + 1] >= e.height)
        fail(path, line,
             std::string(what) + " (x, y) = (" + std::to_string(ints[f]) + ", " +
                 std::to_string(ints[f + 1]) + ") is outside the row's " +
                 sizeText(e.width, e.height) + " map");
    }
    e.start = movingAiToGridCell(static_cast<int>(ints[4]), static_cast<int>(ints[5]), e.height);
    e.goal = movingAiToGridCell(static_cast<int>(ints[6]), static_cast<int>(ints[7]), e.height);
    const std::string_view length_text = trim(fields[8]);
    if (!parseDouble(length_text, e.optimal_length) || !std::isfinite(e.optimal_length) ||
        e.optimal_length < 0.0)
      fail(path, line,
           "field 9 (optimal length): expected a finite number >= 0, found " + show(length_text));

    if (map) {
      if (e.width != map->width() || e.height != map->height())
        fail(path, line,
             "the row is for a " + sizeText(e.width, e.height) + " map, the map given is " +
                 sizeText(map->width(), map->height()));
      for (int f : {4, 6}) {
        const GridCell cell = f == 4 ? e.start : e.goal;
        if (map->occupied(cell))
          fail(path, line,
               std::string(f == 4 ? "start" : "goal") + " (x, y) = (" + std::to_string(ints[f]) +
                   ", " + std::to_string(ints[f + 1]) + ") (qplan cell (" + std::to_string(cell.x) +
                   ", " + std::to_string(cell.y) +
                   ")) is an obstacle on the map, expected a free cell");
      }
      const std::string problem = lengthProblem(e, *map);
      if (!problem.empty()) {
        if (check == ScenarioCheck::Error || !warnings) fail(path, line, problem);
        warnings->push_back(path + ":" + std::to_string(line) + ": " + problem);
        continue;
      }
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path) {
  return parseScenario(path, nullptr, ScenarioCheck::Error, nullptr);
}

std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path, const GridMap& map,
                                                ScenarioCheck check,
                                                std::vector<std::string>* warnings) {
  return parseScenario(path, &map, check, warnings);
}

std::optional<double> octileShortestPath(const GridMap& map, GridCell start, GridCell goal,
                                         CornerCutting rule) {
  if (map.occupied(start) || map.occupied(goal)) return std::nullopt;
  // Dijkstra (no heuristic): the lengths MovingAI's rows are checked against.
  grid::OctileSearchOptions options;
  options.heuristic = false;
  options.path = false;
  const auto r = grid::octileSearch(map, {start}, {goal}, rule, options);
  if (r.end != grid::OctileSearchEnd::Found) return std::nullopt;
  return r.length;
}

}  // namespace qplan::maps
