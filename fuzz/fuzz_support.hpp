#pragma once
// Shared by the libFuzzer targets of fuzz/: a private scratch folder for the
// loaders that read paths, splitting one input into several files, and the
// rule that only qplan::Error (the documented error channel) is an expected
// outcome. Anything else escapes the target and libFuzzer reports it: a
// crash, a sanitizer report, std::bad_alloc or any other exception type, a
// timeout (-timeout) or too much memory (-rss_limit_mb / -malloc_limit_mb).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/temp_dir.hpp"

namespace qplan::fuzz {

/// One folder per fuzzing process under $TMPDIR (or /tmp), removed at exit.
inline const std::filesystem::path& scratchDir() {
  static const TempDir dir = [] {
    try {
      return TempDir("qplan-fuzz");
    } catch (const Error&) {
      std::abort();  // the harness itself failed, not a parser: never an expected Error
    }
  }();
  return dir.path();
}

/// Writes `bytes` to scratchDir()/name and returns the path.
inline std::string writeScratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();  // the harness itself failed, not the parser
  return path.string();
}

/// Splits `data` at the first occurrence of the line `separator` (the
/// separator line and its '\n' are dropped): {before, after}. Without the
/// separator, after is empty and `found` is false.
struct Split {
  std::string_view before;
  std::string_view after;
  bool found = false;
};
inline Split splitAt(std::string_view data, std::string_view separator) {
  const std::string line = "\n" + std::string(separator) + "\n";
  const auto at = data.find(line);
  if (at == std::string_view::npos) return {data, {}, false};
  return {data.substr(0, at + 1), data.substr(at + line.size()), true};
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `body`, treating qplan::Error as the expected rejection of bad input.
template <class Body>
int expectOnlyQplanErrors(Body&& body) {
  try {
    body();
  } catch (const qplan::Error&) {
  }
  return 0;
}

}  // namespace qplan::fuzz
