#include "qplan/maps/map_files.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <queue>
#include <string_view>
#include <system_error>
#include <utility>

#include "qplan/errors.hpp"
#include "qplan/grid/shortest_path.hpp"

namespace qplan::maps {
namespace {

namespace fs = std::filesystem;

constexpr long long kMaxSide = 1LL << 20;
constexpr long long kMaxCells = 1LL << 28;

// ------------------------------------------------------------- messages --

[[noreturn]] void fail(const std::string& path, long long line, const std::string& what) {
  throw FileFormatError(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                        what);
}

// Binary image data: a byte offset and, when known, the pixel in file order.
[[noreturn]] void failAtByte(const std::string& path, long long offset, long long column,
                             long long row, const std::string& what) {
  std::string where = path + ": byte " + std::to_string(offset);
  if (column >= 0)
    where += " (pixel (" + std::to_string(column) + ", " + std::to_string(row) + ") in file order)";
  throw FileFormatError(where + ": " + what);
}

// A short, printable rendering of found text: "abc", with control bytes as
// \xNN and long text cut.
std::string show(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (s.size() > kMax) out += "...";
  return out + "\"";
}

std::string showChar(char ch) {
  const auto c = static_cast<unsigned char>(ch);
  if (c > 0x20 && c < 0x7f) return std::string("'") + ch + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
  return buf;
}

std::string sizeText(long long w, long long h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// ------------------------------------------------------------ text input --

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail(path, 0, "cannot open: no such file");
  if (fs::is_directory(status)) fail(path, 0, "cannot open: expected a file, found a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path, 0, "read error");
  return data;
}

// Lines without their '\n' (and without a trailing '\r'); a final '\n' does
// not start another line. Element i is line i + 1.
std::vector<std::string_view> splitLines(const std::string& data) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < data.size()) {
    std::size_t end = data.find('\n', start);
    if (end == std::string::npos) end = data.size();
    std::string_view line(data.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

std::vector<std::string_view> splitOn(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    if (end == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
}

bool parseInt(std::string_view s, long long& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool parseDouble(std::string_view s, double& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  return ec == std::errc() && ptr == end;
}

// ----------------------------------------------------------------- Netpbm --

struct Pnm {
  int width = 0;
  int height = 0;
  int maxval = 0;
  int channels = 1;
  std::vector<std::uint16_t> samples;  // row-major, file row 0 first, channels interleaved
};

// Reads a Netpbm image whose magic is P<plain> (ASCII samples) or P<raw>
// (binary samples, big-endian when maxval > 255). The whole raster is checked
// (size, every sample <= maxval) before anything is returned.
Pnm readPnm(const std::string& path, const char* kind, char plain, char raw, int channels) {
  const std::string data = readWholeFile(path);
  const std::string_view view(data);
  const std::string magics = std::string("\"P") + plain + "\" or \"P" + raw + "\"";
  if (data.size() < 2 || data[0] != 'P' || (data[1] != plain && data[1] != raw)) {
    std::string found;
    if (data.empty())
      found = "an empty file";
    else if (data.size() >= 4 && data.compare(0, 4, "\x89PNG") == 0)
      found = "a PNG file (only Netpbm images are read)";
    else
      found = show(view.substr(0, 2));
    fail(path, 1,
         std::string("expected a ") + kind + " image (magic " + magics + "), found " + found);
  }
  const bool binary = data[1] == raw;
  std::size_t pos = 2;
  long long line = 1;

  // Skips whitespace and '#' comments; true when anything was skipped.
  auto skipSpace = [&]() {
    const std::size_t before = pos;
    while (pos < data.size()) {
      if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (isSpace(data[pos])) {
        if (data[pos] == '\n') ++line;
        ++pos;
      } else {
        break;
      }
    }
    return pos > before;
  };
  // The digits at pos (possibly none), consumed.
  auto takeDigits = [&]() {
    const std::size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    return view.substr(start, pos - start);
  };

  long long header[3] = {0, 0, 0};
  const char* names[3] = {"the width", "the height", "the maxval"};
  const long long limits[3] = {kMaxSide, kMaxSide, 65535};
  for (int k = 0; k < 3; ++k) {
    const bool separated = skipSpace();
    if (pos >= data.size())
      fail(path, line, std::string("expected ") + names[k] + " in the header, found end of file");
    if (!separated)
      fail(
          path, line,
          std::string("expected whitespace before ") + names[k] + ", found " + showChar(data[pos]));
    const std::string_view digits = takeDigits();
    if (digits.empty())
      fail(path, line,
           std::string("expected ") + names[k] + " (a decimal number), found " +
               showChar(data[pos]));
    long long value = 0;
    if (digits.size() > 9 || !parseInt(digits, value) || value < 1 || value > limits[k])
      fail(path, line,
           std::string("expected ") + names[k] + " in 1.." + std::to_string(limits[k]) +
               ", found " + std::string(digits));
    if (pos < data.size() && !isSpace(data[pos]))
      fail(path, line,
           std::string("expected whitespace after ") + names[k] + ", found " + showChar(data[pos]));
    header[k] = value;
  }
  const long long width = header[0], height = header[1], maxval = header[2];
  if (width * height > kMaxCells)
    fail(path, line,
         "image of " + sizeText(width, height) + " pixels exceeds the limit of " +
             std::to_string(kMaxCells) + " cells");

  Pnm pnm;
  pnm.width = static_cast<int>(width);
  pnm.height = static_cast<int>(height);
  pnm.maxval = static_cast<int>(maxval);
  pnm.channels = channels;
  const long long count = width * height * channels;
  auto pixelOf = [&](long long sample, long long& column, long long& row) {
    const long long pixel = sample / channels;
    column = pixel % width;
    row = pixel / width;
  };

  if (binary) {
    if (pos >= data.size())
      failAtByte(path, static_cast<long long>(pos), -1, -1,
                 "expected one whitespace byte after the maxval and then the pixel data, found "
                 "end of file");
    ++pos;  // exactly one whitespace byte ends the header
    const long long bytes_per_sample = maxval > 255 ? 2 : 1;
    const long long expected = count * bytes_per_sample;
    const long long available = static_cast<long long>(data.size() - pos);
    if (available < expected) {
      long long column = 0, row = 0;
      pixelOf(available / bytes_per_sample, column, row);
      failAtByte(path, static_cast<long long>(data.size()), column, row,
                 "truncated pixel data: a " + sizeText(width, height) + " image with maxval " +
                     std::to_string(maxval) + " needs " + std::to_string(expected) +
                     " bytes after the header (which ends at byte " + std::to_string(pos) +
                     "), found " + std::to_string(available) + " bytes");
    }
    if (available > expected)
      failAtByte(path, static_cast<long long>(pos) + expected, -1, -1,
                 "expected the end of the file after the last pixel, found " +
                     std::to_string(available - expected) +
                     " more bytes (is the header's width x height " + sizeText(width, height) +
                     " right?)");
    pnm.samples.resize(static_cast<std::size_t>(count));
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data() + pos);
    for (long long i = 0; i < count; ++i) {
      const unsigned value = bytes_per_sample == 2
                                 ? (static_cast<unsigned>(bytes[2 * i]) << 8) | bytes[2 * i + 1]
                                 : bytes[i];
      if (value > maxval) {
        long long column = 0, row = 0;
        pixelOf(i, column, row);
        failAtByte(path, static_cast<long long>(pos) + i * bytes_per_sample, column, row,
                   "expected a sample value in 0.." + std::to_string(maxval) +
                       " (the maxval), found " + std::to_string(value));
      }
      pnm.samples[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(value);
    }
    return pnm;
  }

  // Plain (ASCII) samples: decimal numbers separated by whitespace.
  pnm.samples.reserve(static_cast<std::size_t>(std::min<long long>(count, data.size() / 2 + 1)));
  for (long long i = 0; i < count; ++i) {
    const bool separated = skipSpace();
    long long column = 0, row = 0;
    pixelOf(i, column, row);
    const std::string where =
        "pixel (" + std::to_string(column) + ", " + std::to_string(row) + ") in file order: ";
    if (pos >= data.size())
      fail(path, line,
           where + "expected " + std::to_string(count) + " sample values (" +
               sizeText(width, height) + " x " + std::to_string(channels) +
               "), found end of file after " + std::to_string(i));
    if (!separated)
      fail(path, line,
           where + "expected whitespace between sample values, found " + showChar(data[pos]));
    const std::string_view digits = takeDigits();
    if (digits.empty())
      fail(path, line,
           where + "expected a sample value (a decimal number), found " + showChar(data[pos]));
    long long value = 0;
    if (digits.size() > 9 || !parseInt(digits, value) || value > maxval)
      fail(path, line,
           where + "expected a sample value in 0.." + std::to_string(maxval) +
               " (the maxval), found " + std::string(digits));
    pnm.samples.push_back(static_cast<std::uint16_t>(value));
  }
  skipSpace();
  if (pos < data.size())
    fail(path, line,
         "expected the end of the file after the " + std::to_string(count) +
             " sample values, found " + showChar(data[pos]) + " (is the header's width x height " +
             sizeText(width, height) + " right?)");
  return pnm;
}

// ------------------------------------------------------------------ YAML --

long long yamlLine(const YAML::Node& node, long long fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string yamlKind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return show(node.Scalar());
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
  }
  return "something else";
}

}  // namespace

// --------------------------------------------------------------- MovingAI --

GridMap loadMovingAiMap(const std::string& path) {
  const std::string data = readWholeFile(path);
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
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(width * height));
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
      blocked[static_cast<std::size_t>(r * width + c)] = is_blocked ? 1 : 0;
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

std::vector<ScenarioEntry> parseScenario(const std::string& path, const GridMap* map) {
  const std::string data = readWholeFile(path);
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
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path) {
  return parseScenario(path, nullptr);
}

std::vector<ScenarioEntry> loadMovingAiScenario(const std::string& path, const GridMap& map) {
  return parseScenario(path, &map);
}

std::optional<double> octileShortestPath(const GridMap& map, GridCell start, GridCell goal,
                                         CornerCutting rule) {
  if (map.occupied(start) || map.occupied(goal)) return std::nullopt;
  if (start == goal) return 0.0;
  const int width = map.width();
  const auto index = [width](int x, int y) { return static_cast<std::size_t>(y) * width + x; };
  std::vector<double> dist(static_cast<std::size_t>(width) * map.height(),
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[index(start.x, start.y)] = 0.0;
  open.push({0.0, index(start.x, start.y)});
  const std::size_t target = index(goal.x, goal.y);
  while (!open.empty()) {
    const auto [d, at] = open.top();
    open.pop();
    if (d > dist[at]) continue;
    if (at == target) return d;
    grid::forEachOctileStep(map, static_cast<int>(at % width), static_cast<int>(at / width), rule,
                            [&, d = d](int nx, int ny, double cost) {
                              const double nd = d + cost;
                              const std::size_t next = index(nx, ny);
                              if (nd < dist[next]) {
                                dist[next] = nd;
                                open.push({nd, next});
                              }
                            });
  }
  return std::nullopt;
}

// ---------------------------------------------------------- ROS map_server --

RosMapYaml loadRosMapYaml(const std::string& yaml_path) {
  const std::string text = readWholeFile(yaml_path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(yaml_path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "expected YAML, " + e.msg);
  } catch (const YAML::Exception& e) {
    fail(yaml_path, 0, std::string("expected YAML: ") + e.what());
  }
  static const char* kRequired[] = {"image",  "resolution",      "origin",
                                    "negate", "occupied_thresh", "free_thresh"};
  const std::string key_list =
      "image, resolution, origin, negate, occupied_thresh, free_thresh and optionally mode";
  if (!root.IsMap())
    fail(yaml_path, root.IsDefined() && !root.IsNull() ? yamlLine(root, 1) : 1,
         "expected a mapping with the map_server keys (" + key_list + "), found " + yamlKind(root));

  RosMapYaml out;
  try {
    std::vector<std::pair<std::string, YAML::Node>> values;
    std::vector<long long> key_lines;
    for (const auto& kv : root) {
      const long long key_line = yamlLine(kv.first, 0);
      if (!kv.first.IsScalar())
        fail(yaml_path, key_line, "expected a key name, found " + yamlKind(kv.first));
      const std::string key = kv.first.Scalar();
      const bool known = key == "mode" || std::find_if(std::begin(kRequired), std::end(kRequired),
                                                       [&](const char* k) { return key == k; }) !=
                                              std::end(kRequired);
      if (!known)
        fail(yaml_path, key_line, "unknown key " + show(key) + ", expected one of " + key_list);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i].first == key)
          fail(yaml_path, key_line,
               "duplicate key " + show(key) + " (first given on line " +
                   std::to_string(key_lines[i]) + ")");
      values.emplace_back(key, kv.second);
      key_lines.push_back(key_line);
    }
    auto find = [&](const std::string& key, long long& line) -> const YAML::Node* {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i].first == key) {
          line = yamlLine(values[i].second, key_lines[i]);
          return &values[i].second;
        }
      return nullptr;
    };
    for (const char* key : kRequired) {
      long long ignored = 0;
      if (!find(key, ignored))
        fail(yaml_path, 0,
             std::string("missing key '") + key + "' (map_server needs " + key_list + ")");
    }
    auto number = [&](const YAML::Node& node, long long line, const std::string& what) {
      double v = 0.0;
      if (!node.IsScalar() || !parseDouble(trim(node.Scalar()), v) || !std::isfinite(v))
        fail(yaml_path, line, what + ": expected a finite number, found " + yamlKind(node));
      return v;
    };
    long long line = 0;

    const YAML::Node& image = *find("image", line);
    if (!image.IsScalar() || trim(image.Scalar()).empty())
      fail(yaml_path, line, "'image': expected the image file name, found " + yamlKind(image));
    out.image = image.Scalar();
    fs::path image_path(out.image);
    if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
    out.image_path = image_path.string();
    {
      std::error_code ec;
      const fs::file_status status = fs::status(image_path, ec);
      if (!fs::exists(status) || fs::is_directory(status))
        fail(yaml_path, line,
             "'image': expected an existing image file, found " + show(out.image) +
                 " (looked for " + out.image_path +
                 (fs::exists(status) ? ", a directory)" : ", no such file)"));
    }

    const YAML::Node& resolution = *find("resolution", line);
    out.resolution = number(resolution, line, "'resolution'");
    if (!(out.resolution > 0.0))
      fail(yaml_path, line,
           "'resolution': expected a cell size > 0 (metres per cell), found " +
               yamlKind(resolution));

    const YAML::Node& origin = *find("origin", line);
    if (!origin.IsSequence() || origin.size() != 3)
      fail(yaml_path, line,
           "'origin': expected [x, y, yaw], found " +
               (origin.IsSequence() ? "a sequence of " + std::to_string(origin.size()) + " items"
                                    : yamlKind(origin)));
    const char* origin_names[3] = {"'origin' x", "'origin' y", "'origin' yaw"};
    double origin_values[3] = {};
    for (std::size_t i = 0; i < 3; ++i)
      origin_values[i] =
          number(origin[i], yamlLine(origin[i], line), origin_names[static_cast<int>(i)]);
    out.origin_x = origin_values[0];
    out.origin_y = origin_values[1];
    out.origin_yaw = origin_values[2];
    if (out.origin_yaw != 0.0)
      fail(yaml_path, yamlLine(origin[2], line),
           "'origin' yaw: expected 0 (a GridMap is axis-aligned; rotated maps are not supported), "
           "found " +
               yamlKind(origin[2]));

    const YAML::Node& negate = *find("negate", line);
    {
      const std::string v = negate.IsScalar() ? std::string(trim(negate.Scalar())) : std::string();
      std::string lower = v;
      std::transform(lower.begin(), lower.end(), lower.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (lower == "0" || lower == "false")
        out.negate = false;
      else if (lower == "1" || lower == "true")
        out.negate = true;
      else
        fail(yaml_path, line, "'negate': expected 0, 1, true or false, found " + yamlKind(negate));
    }

    long long occ_line = 0, free_line = 0;
    const YAML::Node& occ = *find("occupied_thresh", occ_line);
    const YAML::Node& free_node = *find("free_thresh", free_line);
    out.occupied_thresh = number(occ, occ_line, "'occupied_thresh'");
    out.free_thresh = number(free_node, free_line, "'free_thresh'");
    if (out.occupied_thresh < 0.0 || out.occupied_thresh > 1.0)
      fail(yaml_path, occ_line,
           "'occupied_thresh': expected a probability in [0, 1], found " + yamlKind(occ));
    if (out.free_thresh < 0.0 || out.free_thresh > 1.0)
      fail(yaml_path, free_line,
           "'free_thresh': expected a probability in [0, 1], found " + yamlKind(free_node));
    if (out.free_thresh > out.occupied_thresh)
      fail(yaml_path, free_line,
           "'free_thresh': expected free_thresh <= occupied_thresh (" + yamlKind(occ) +
               "), found " + yamlKind(free_node));

    if (const YAML::Node* mode = find("mode", line)) {
      const std::string v = mode->IsScalar() ? std::string(trim(mode->Scalar())) : std::string();
      if (v == "trinary")
        out.mode = RosMapMode::Trinary;
      else if (v == "scale")
        out.mode = RosMapMode::Scale;
      else if (v == "raw")
        fail(yaml_path, line,
             "'mode': \"raw\" is not supported (its pixels are occupancy values, not colours); "
             "expected \"trinary\" or \"scale\"");
      else
        fail(yaml_path, line,
             "'mode': expected \"trinary\" or \"scale\", found " + yamlKind(*mode));
    }
  } catch (const YAML::Exception& e) {
    fail(yaml_path, e.mark.line >= 0 ? e.mark.line + 1 : 0, std::string("invalid YAML: ") + e.msg);
  }
  return out;
}

RosCell classifyRosPixel(int value, int maxval, const RosMapYaml& yaml) {
  if (maxval < 1 || value < 0 || value > maxval)
    throw Error("classifyRosPixel: value " + std::to_string(value) + " outside 0..maxval " +
                std::to_string(maxval));
  const double p = yaml.negate ? static_cast<double>(value) / maxval
                               : static_cast<double>(maxval - value) / maxval;
  if (p > yaml.occupied_thresh) return RosCell::Occupied;
  if (p < yaml.free_thresh) return RosCell::Free;
  return RosCell::Unknown;
}

GridMap loadRosMap(const std::string& yaml_path, bool unknown_is_occupied) {
  const RosMapYaml yaml = loadRosMapYaml(yaml_path);
  Pnm pnm;
  try {
    pnm = readPnm(yaml.image_path, "PGM", '2', '5', 1);
  } catch (const FileFormatError& e) {
    throw FileFormatError(std::string(e.what()) + " (the image of " + yaml_path + ")");
  }
  GridMap map(pnm.width, pnm.height, yaml.resolution,
              Eigen::Vector2d(yaml.origin_x, yaml.origin_y));
  for (int r = 0; r < pnm.height; ++r)
    for (int c = 0; c < pnm.width; ++c) {
      const int value = pnm.samples[static_cast<std::size_t>(r) * pnm.width + c];
      const RosCell cell = classifyRosPixel(value, pnm.maxval, yaml);
      const bool occupied =
          cell == RosCell::Occupied || (cell == RosCell::Unknown && unknown_is_occupied);
      if (occupied) map.setOccupied(c, pnm.height - 1 - r, true);
    }
  return map;
}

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
  const std::string data = readWholeFile(path);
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

  // Line i of the grid holds x = i, value j of it y = j (OMPL's grid[x][y]).
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(width * height));
  long long x = 0;
  for (; index < lines.size() && x < width; ++index) {
    const long long line = static_cast<long long>(index) + 1;
    const auto tokens = splitWhitespace(lines[index]);
    if (tokens.empty()) continue;
    if (static_cast<long long>(tokens.size()) != height)
      fail(path, line,
           "expected " + std::to_string(height) +
               " values (the discretization height) on grid "
               "line " +
               std::to_string(x + 1) + " of " + std::to_string(width) + ", found " +
               std::to_string(tokens.size()));
    for (long long y = 0; y < height; ++y) {
      const std::string_view v = tokens[static_cast<std::size_t>(y)];
      if (v != "0" && v != "1")
        fail(path, line,
             "value " + std::to_string(y + 1) + " of " + std::to_string(height) + " (cell (" +
                 std::to_string(x) + ", " + std::to_string(y) +
                 ")): expected 0 (free) or 1 (obstacle), found " + show(v));
      blocked[static_cast<std::size_t>(y * width + x)] = v == "1" ? 1 : 0;
    }
    ++x;
  }
  if (x < width)
    fail(path, static_cast<long long>(lines.size()) + 1,
         "expected " + std::to_string(width) +
             " grid lines (the discretization width), found end "
             "of file after " +
             std::to_string(x));
  for (; index < lines.size(); ++index)
    if (!trim(lines[index]).empty())
      fail(path, static_cast<long long>(index) + 1,
           "expected the end of the file after the " + std::to_string(width) +
               " grid lines, found " + show(lines[index]));

  OmplTextGrid out;
  out.map = GridMap(static_cast<int>(width), static_cast<int>(height));
  for (int y = 0; y < out.map.height(); ++y)
    for (int cx = 0; cx < out.map.width(); ++cx)
      if (blocked[static_cast<std::size_t>(y) * out.map.width() + cx])
        out.map.setOccupied(cx, y, true);
  if (start_line) out.start = GridCell{static_cast<int>(start[0]), static_cast<int>(start[1])};
  if (goal_line) out.goal = GridCell{static_cast<int>(goal[0]), static_cast<int>(goal[1])};
  return out;
}

// ---------------------------------------------------------------- dispatch --

GridMap loadMapFile(const std::string& path, bool unknown_is_occupied) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".map") return loadMovingAiMap(path);
  if (ext == ".yaml" || ext == ".yml") return loadRosMap(path, unknown_is_occupied);
  if (ext == ".ppm") return loadOmplPpm(path).map;
  if (ext == ".txt") return loadOmplTextGrid(path).map;
  std::string hint;
  if (ext == ".pgm")
    hint =
        " (a PGM needs its map_server YAML for resolution, origin and thresholds: pass the "
        ".yaml)";
  else if (ext == ".scen")
    hint = " (a .scen is a MovingAI scenario list, not a map: use loadMovingAiScenario)";
  fail(path, 0,
       "expected a map file ending in .map (MovingAI), .yaml/.yml (ROS map_server), .ppm (OMPL "
       "maze) or .txt (OMPL text grid), found " +
           (ext.empty() ? std::string("no extension") : show(ext)) + hint);
}

}  // namespace qplan::maps
