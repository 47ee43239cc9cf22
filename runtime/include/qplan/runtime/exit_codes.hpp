#pragma once
// The qplan CLI's documented exit codes (README, docs/reliability.md).
#include <exception>

namespace qplan::app {

/// The exit code of an exception (0 ok is not an exception):
/// 2 ConfigError, 3 PluginError, 4 FileFormatError, 6 NonFiniteError, else 1.
int exitCodeOf(const std::exception& e);
/// "config error", "plugin error", "file error", "numerical error" or "error".
const char* errorLabelOf(const std::exception& e);

}  // namespace qplan::app
