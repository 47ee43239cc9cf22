#include "map_file_common.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan::maps::detail {

namespace fs = std::filesystem;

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

std::string readWholeFile(const std::string& path, const std::string& what) {
  return readInputFile(path, what, InputKind::DataFile, kMaxDataFileBytes);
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

}  // namespace qplan::maps::detail
