#pragma once
// Test helpers for configure() contracts and config checks: bad params are a
// ConfigError that names the offending key.
#include <gtest/gtest.h>

#include <string>

#include "qplan/errors.hpp"
#include "qplan/params.hpp"

namespace qplan::test {

/// Expects `Plugin{}.configure(params)` to throw a ConfigError whose message names `key`.
template <class Plugin>
void expectConfigErrorNaming(Params params, const std::string& key) {
  Plugin plugin;
  try {
    plugin.configure(params);
    ADD_FAILURE() << "no ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

/// Runs `f`, expects it to throw a ConfigError, and returns its message ("" and
/// a test failure when it throws something else or nothing).
template <class F>
std::string configError(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ConfigError, nothing thrown";
  return {};
}

}  // namespace qplan::test
