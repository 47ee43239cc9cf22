#pragma once
// Typed exceptions for load and configure failures. Expected outcomes inside a
// loop (collision, timeout) are status values, never exceptions.
#include <stdexcept>
#include <string>

namespace qplan {

/// Root of every exception qplan throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A config or parameter problem. The message names the file, the line when
/// known, the key, and what was expected.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A data file (map, weights, rules table) that cannot be read as its format.
class FileFormatError : public Error {
 public:
  using Error::Error;
};

/// Base of every plugin-loading failure.
class PluginError : public Error {
 public:
  using Error::Error;
};
/// No plugin of that name on the search path; the message lists what is there.
class PluginNotFoundError : public PluginError {
 public:
  using PluginError::PluginError;
};
/// The plugin exists but implements another interface kind.
class PluginKindError : public PluginError {
 public:
  using PluginError::PluginError;
};
/// The plugin was built against another qplan plugin ABI.
class PluginAbiError : public PluginError {
 public:
  using PluginError::PluginError;
};
/// The shared object opened but lacks the qplan entry point.
class PluginSymbolError : public PluginError {
 public:
  using PluginError::PluginError;
};
/// The plugin threw something other than a ConfigError from configure().
class PluginConfigureError : public PluginError {
 public:
  using PluginError::PluginError;
};

}  // namespace qplan
