// Inputs the libFuzzer targets of fuzz/ (or the reproducers run
// through them) turned up, each a regression test of the release suite: the
// parser must reject them with the documented qplan::Error subclass and a
// message naming the file, instead of crashing, throwing a foreign exception
// type or exhausting memory. docs/reliability.md lists them.
#include <gtest/gtest.h>

#include <string>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"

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
                  "k.yaml:1:3: a key must be a plain name, got a sequence");
  EXPECT_CONTAINS(errorOf<ConfigError>([] { parseConfig("m:\n  {x: 1}: 2\n", "k.yaml"); }),
                  "k.yaml:2:3: a key of 'm' must be a plain name, got a map");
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
                  "laughs.yaml: YAML aliases expand to more than");
  // Aliases within the bound still work, as copies.
  const Params ok = parseConfig("a: &m {x: 1, y: [1, 2]}\nb: *m\n", "ok.yaml");
  EXPECT_EQ(ok.child("b").getIntList("y").size(), 2u);
}

}  // namespace
}  // namespace qplan
