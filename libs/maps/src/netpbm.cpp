// The Netpbm reader (PGM for ROS map_server, PPM for OMPL mazes).
#include <algorithm>
#include <string>

#include "map_file_common.hpp"

namespace qplan::maps::detail {

// Reads a Netpbm image whose magic is P<plain> (ASCII samples) or P<raw>
// (binary samples, big-endian when maxval > 255). The whole raster is checked
// (size, every sample <= maxval) before anything is returned.
Pnm readPnm(const std::string& path, const char* kind, char plain, char raw, int channels) {
  const std::string data = readWholeFile(path, std::string(kind) + " image");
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

}  // namespace qplan::maps::detail
