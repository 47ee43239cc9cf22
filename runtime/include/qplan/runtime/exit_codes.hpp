#pragma once
// The qplan CLI's documented exit codes (README, docs/reliability.md).
#include <exception>

namespace qplan::runtime {

/// Exit code of every command-line usage error (unknown subcommand or
/// option, missing or malformed argument): sysexits.h's EX_USAGE.
inline constexpr int kExitUsage = 64;

/// Exit code of `qplan check-plugin` when the plugin loads but fails a check.
inline constexpr int kExitChecksFailed = 5;

/// The exit code of an exception (0 ok is not an exception):
/// 2 ConfigError, 3 PluginError, 4 FileFormatError, 6 NonFiniteError, else 1.
int exitCodeOf(const std::exception& e);
/// "config error", "plugin error", "file error", "numerical error" or "error".
const char* errorLabelOf(const std::exception& e);

}  // namespace qplan::runtime
