#pragma once
// qplan's parameter file: every policy plugin saves through this, so files
// share one versioned, checksummed layout:
//   "QPLANWT1" | u32 format version | u32 metadata bytes | metadata (key=value\n)
//   | u64 value count | values (float64, little endian) | u64 FNV-1a of all before
// Files are written to a temporary name and renamed, so a crash never leaves a
// half-written file under the final name.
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
/// Throws FileFormatError naming the file and the defect (magic, version,
/// truncation, checksum, missing metadata).
WeightsFile readWeightsFile(const std::string& path);
/// Throws FileFormatError unless metadata[key] == expected.
void expectMetadata(const WeightsFile& file, const std::string& path, const std::string& key,
                    const std::string& expected);

}  // namespace qplan
