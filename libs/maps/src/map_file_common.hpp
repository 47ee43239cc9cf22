#pragma once
// What the map-file readers of libqplan_maps share: error messages in the
// house style (file:line: expected ..., found ...), whole-file text input and
// strict number parsing, size limits, and the Netpbm raster reader behind
// both ROS map_server PGMs and OMPL PPM mazes. Private to libs/maps/src.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace qplan::maps::detail {

inline constexpr long long kMaxSide = 1LL << 20;
inline constexpr long long kMaxCells = 1LL << 28;

// ------------------------------------------------------------- messages --

// Throws FileFormatError "<path>[:<line>]: <what>" (line 0: no line).
[[noreturn]] void fail(const std::string& path, long long line, const std::string& what);
// Binary image data: a byte offset and, when known (column >= 0), the pixel
// in file order.
[[noreturn]] void failAtByte(const std::string& path, long long offset, long long column,
                             long long row, const std::string& what);
// A short, printable rendering of found text: "abc", with control bytes as
// \xNN and long text cut.
std::string show(std::string_view s);
std::string showChar(char ch);
std::string sizeText(long long w, long long h);

// ------------------------------------------------------------ text input --

// The whole file; fails (FileFormatError) when it is missing, a directory or unreadable.
std::string readWholeFile(const std::string& path, const std::string& what);
// Lines without their '\n' (and without a trailing '\r'); a final '\n' does
// not start another line. Element i is line i + 1.
std::vector<std::string_view> splitLines(const std::string& data);
bool isSpace(char c);
std::string_view trim(std::string_view s);
std::vector<std::string_view> splitWhitespace(std::string_view s);
std::vector<std::string_view> splitOn(std::string_view s, char sep);
// Whole-string parses: false on empty text, trailing characters or overflow.
bool parseInt(std::string_view s, long long& out);
bool parseDouble(std::string_view s, double& out);

// ----------------------------------------------------------------- Netpbm --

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
Pnm readPnm(const std::string& path, const char* kind, char plain, char raw, int channels);

}  // namespace qplan::maps::detail
