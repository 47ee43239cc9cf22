#pragma once
// A plugin's complete training state for checkpoints (docs/reliability.md,
// "Run folders and exact resume"), in the weights-file container
// (qplan/weights_file.hpp): named scalars in the metadata, named arrays of
// float64 in the value block. Every value round-trips bit for bit: integers
// are written in decimal, doubles as their IEEE-754 bit pattern, so a resumed
// run continues with exactly the numbers it stopped with. The file is written
// atomically and durably, and its checksum guards against a torn or edited file.
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/rng.hpp"
#include "qplan/weights_file.hpp"

namespace qplan {

/// Builds a state file. Keys may not contain '=' or newlines; each key is used once.
class StateWriter {
 public:
  /// `plugin`: the name the reader checks (the plugin's registered name).
  explicit StateWriter(const std::string& plugin);
  void putInt(const std::string& key, std::int64_t value);
  void putUint(const std::string& key, std::uint64_t value);
  void putDouble(const std::string& key, double value);
  void putString(const std::string& key, const std::string& value);
  void putRng(const std::string& key, const Rng& rng);
  void putArray(const std::string& key, const double* data, std::size_t count);
  /// Writes atomically (qplan/file_io.hpp). Throws Error naming the path.
  void write(const std::string& path) const;

 private:
  void putMeta(const std::string& key, const std::string& value);
  WeightsFile file_;
};

/// Reads a state file written by StateWriter. Every accessor throws
/// FileFormatError naming the file and the key when it is missing or malformed.
class StateReader {
 public:
  /// Throws FileFormatError when the file is not a state file of `plugin`.
  StateReader(const std::string& path, const std::string& plugin);
  std::int64_t getInt(const std::string& key) const;
  std::uint64_t getUint(const std::string& key) const;
  double getDouble(const std::string& key) const;
  std::string getString(const std::string& key) const;
  /// Sets `rng` to the stored state.
  void getRng(const std::string& key, Rng& rng) const;
  /// The stored array; throws unless it has exactly `expected_count` values.
  std::vector<double> getArray(const std::string& key, std::size_t expected_count) const;
  const std::string& path() const { return path_; }

 private:
  const std::string& meta(const std::string& key) const;
  std::string path_;
  WeightsFile file_;
};

}  // namespace qplan
