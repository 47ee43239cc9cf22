#pragma once
// Typed exceptions for load and configure failures. Expected outcomes inside a
// loop (collision, timeout) are status values, never exceptions.
//
// Every class has an out-of-line destructor (its key function) in
// libqplan_core, so its vtable and type_info live there, not in the plugin
// that throws it. A ConfigError thrown by a plugin therefore stays valid after
// that plugin's library is unloaded during stack unwinding.
#include <stdexcept>
#include <string>

namespace qplan {

/// Root of every exception qplan throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

/// A config or parameter problem. The message names the file, the line when
/// known, the key, and what was expected.
class ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

/// A data file (map, weights, rules table) that cannot be read as its format.
class FileFormatError : public Error {
 public:
  using Error::Error;
  ~FileFormatError() override;
};

/// A value that must be finite was not: an observation, reward or loss during
/// training (the run diverged or a plugin emitted NaN/inf), or a parameter
/// read from a file. The message names the source, the round and the value.
class NonFiniteError : public Error {
 public:
  using Error::Error;
  ~NonFiniteError() override;
};

/// Base of every plugin-loading failure.
class PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};
/// No plugin of that name on the search path; the message lists what is there.
class PluginNotFoundError : public PluginError {
 public:
  using PluginError::PluginError;
  ~PluginNotFoundError() override;
};
/// The plugin exists but implements another interface kind.
class PluginKindError : public PluginError {
 public:
  using PluginError::PluginError;
  ~PluginKindError() override;
};
/// The plugin was built against another qplan plugin ABI.
class PluginAbiError : public PluginError {
 public:
  using PluginError::PluginError;
  ~PluginAbiError() override;
};
/// The shared object opened but lacks the qplan entry point.
class PluginSymbolError : public PluginError {
 public:
  using PluginError::PluginError;
  ~PluginSymbolError() override;
};
/// The plugin threw something other than a ConfigError from configure().
class PluginConfigureError : public PluginError {
 public:
  using PluginError::PluginError;
  ~PluginConfigureError() override;
};

}  // namespace qplan
