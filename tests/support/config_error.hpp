#pragma once
// A test helper for configure() contracts: bad params are a ConfigError that
// names the offending key.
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

}  // namespace qplan::test
