#pragma once
// Small helpers shared by tests anywhere: EXPECT_CONTAINS, TempDir, reading,
// writing and snapshotting files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "qplan/temp_dir.hpp"

namespace qplan_test {

/// EXPECT_CONTAINS(haystack, needle): prints the whole haystack on failure.
inline ::testing::AssertionResult containsImpl(const char* h_expr, const char* n_expr,
                                               const std::string& haystack,
                                               const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << h_expr << " does not contain " << n_expr << " (\"" << needle << "\"); it is:\n"
         << haystack;
}
#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_PRED_FORMAT2(::qplan_test::containsImpl, haystack, needle)
#define EXPECT_NOT_CONTAINS(haystack, needle) \
  EXPECT_EQ(std::string(haystack).find(needle), std::string::npos) << (haystack)

/// A fresh empty directory, removed with everything in it at the end of the scope.
using qplan::TempDir;

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

/// Every file under `dir` with its content (a snapshot to compare).
inline std::map<std::string, std::string> snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files[std::filesystem::relative(e.path(), dir).string()] = readFile(e.path().string());
  return files;
}

}  // namespace qplan_test
