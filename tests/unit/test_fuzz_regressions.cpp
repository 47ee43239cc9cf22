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

}  // namespace
}  // namespace qplan
