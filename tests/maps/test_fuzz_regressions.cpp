// Inputs the libFuzzer targets of fuzz/ (or the reproducers run
// through them) turned up, each a regression test of the release suite: the
// parser must reject them with the documented qplan::Error subclass and a
// message naming the file, instead of crashing, throwing a foreign exception
// type or exhausting memory. docs/reliability.md lists them.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/params.hpp"

namespace qplan {
namespace {

template <class Error, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << typeid(Error).name() << ", got " << typeid(e).name() << ": "
                  << e.what();
    return {};
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "'" << (haystack) << "' does not contain '" << (needle) << "'"

// fuzz_config: yaml-cpp's BadConversion escaped parseConfig for a key that is
// a sequence or a map (valid YAML, no config key).
TEST(FuzzRegression, ConfigComplexKeyIsAConfigError) {
  EXPECT_CONTAINS(errorOf<ConfigError>([] { parseConfig("? [a, b]\n: 1\n", "k.yaml"); }),
                  "k.yaml:1: top level: keys must be plain scalars, found a list as a key");
  EXPECT_CONTAINS(errorOf<ConfigError>([] { parseConfig("m:\n  {x: 1}: 2\n", "k.yaml"); }),
                  "k.yaml:2: m: keys must be plain scalars, found a map as a key");
}

// fuzz_config: nested aliases ("billion laughs") expanded without bound into
// Params nodes: 8 lines of 10 aliases each, 10^8 values, ran out of time and
// memory. Now refused once the expansion passes the documented bound.
TEST(FuzzRegression, ConfigAliasExpansionIsBounded) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) yaml += ", " + prev;
    yaml += "]\n";
  }
  EXPECT_CONTAINS(errorOf<ConfigError>([&] { parseConfig(yaml, "laughs.yaml"); }),
                  "laughs.yaml:1: the document expands to more than");
  // Aliases within the bound still work, as copies.
  const Params ok = parseConfig("a: &m {x: 1, y: [1, 2]}\nb: *m\n", "ok.yaml");
  EXPECT_EQ(ok.child("b").getIntList("y").size(), 2u);
}

// fuzz_override: every level of a --set path stores its whole dotted path, so
// one 60 KB assignment of 30000 keys needed a gigabyte (a timeout under the
// fuzz preset). Paths are limited to 64 keys; 64 still work.
TEST(FuzzRegression, OverridePathDepthIsBounded) {
  std::string deep = "b";
  for (int i = 1; i < 30000; ++i) deep += ".b";
  Params params = parseConfig("a: 1\n", "o.yaml");
  EXPECT_CONTAINS(errorOf<ConfigError>([&] { params.applyOverride(deep + "=1"); }),
                  "more than 64 keys in the path");
  EXPECT_FALSE(params.has("b"));
  std::string ok = "c";
  for (int i = 1; i < 64; ++i) ok += ".c";
  params.applyOverride(ok + "=2");
  Params leaf = params;
  for (int i = 1; i < 64; ++i) leaf = leaf.child("c");
  EXPECT_EQ(leaf.getInt("c"), 2);
}

/// Writes `text` to a per-process file in the temp folder and returns its path.
std::string tempFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("qplan-fuzz-regression-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/// Peak resident set size of this process so far, in MiB.
long peakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

// fuzz_movingai_map: a header claiming 16384x16384 (the cell limit) and no
// rows allocated and zeroed 256 MB before reading the first row (12 s under
// the fuzz preset's sanitizers: a timeout). The loader must refuse the file
// without memory in proportion to the header's claim.
TEST(FuzzRegression, MovingAiMapHeaderAloneAllocatesNothingLarge) {
  const std::string path =
      tempFile("big.map", "type octile\nheight 16384\nwidth 16384\nmap\n...\n");
  const long before = peakRssMiB();
  const std::string message = errorOf<FileFormatError>([&] { maps::loadMovingAiMap(path); });
  EXPECT_CONTAINS(message, path + ":5: expected a map row of 16384 characters");
  EXPECT_LT(peakRssMiB() - before, 64) << "MiB of peak RSS for a 46-byte file";
  std::filesystem::remove(path);
}

// fuzz_ompl_text_grid: the same for OMPL's text grid, whose header
// "discretization(cells): 16384 16384" sized a 256 MB buffer up front.
TEST(FuzzRegression, OmplTextGridHeaderAloneAllocatesNothingLarge) {
  const std::string path =
      tempFile("big.txt", "discretization(cells): 16384 16384\nenvironment:\n0 1\n");
  const long before = peakRssMiB();
  const std::string message = errorOf<FileFormatError>([&] { maps::loadOmplTextGrid(path); });
  // Values are read in stream order (OMPL's): the error comes at the end of
  // the file, after the two values it holds.
  EXPECT_CONTAINS(message,
                  path +
                      ":4: expected 268435456 grid values (discretization width 16384 x height "
                      "16384, read in stream order as OMPL does), found end of file after 2");
  EXPECT_LT(peakRssMiB() - before, 64) << "MiB of peak RSS for a 50-byte file";
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace qplan
