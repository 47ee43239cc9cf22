#pragma once
// qplan's parameter file: every policy plugin saves through this, so files
// share one versioned, checksummed layout:
//   "QPLANWT1" | u32 format version | u32 metadata bytes | metadata (key=value\n)
//   | u64 value count | values (float64, little endian) | u64 FNV-1a of all before
// Files are written atomically and durably (qplan/file_io.hpp), so a crash
// never leaves a half-written file under the final name.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace qplan {

struct WeightsFile {
  std::map<std::string, std::string> metadata;  // must include "plugin"
  std::vector<double> values;
};

inline constexpr std::uint32_t kWeightsFormatVersion = 1;

void writeWeightsFile(const std::string& path, const WeightsFile& file);
/// Whether readWeightsFile accepts NaN and infinite values. Parameters a
/// policy acts on must be finite (the default): a checksum guards against
/// corruption, not against a diverged run or a file written by other code.
enum class NonFiniteValues { Refuse, Keep };

/// Throws FileFormatError naming the file and the defect (not a regular file,
/// over kMaxDataFileBytes, magic, version, truncation, checksum, missing
/// metadata), and NonFiniteError naming the parameter when a value is NaN or
/// infinite and `non_finite` is Refuse.
WeightsFile readWeightsFile(const std::string& path,
                            NonFiniteValues non_finite = NonFiniteValues::Refuse);
/// Throws FileFormatError unless metadata[key] == expected.
void expectMetadata(const WeightsFile& file, const std::string& path, const std::string& key,
                    const std::string& expected);
/// metadata[key] as a non-negative decimal integer (as std::to_string wrote
/// it; std::stoll's leading blanks and sign are accepted), or `fallback` when
/// the key is absent. Throws FileFormatError naming the file, key and value
/// otherwise.
std::int64_t metadataCount(const WeightsFile& file, const std::string& path, const std::string& key,
                           std::int64_t fallback);

}  // namespace qplan
