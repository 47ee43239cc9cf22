#include "qplan/weights_file.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <sstream>

#include "qplan/bit_cast.hpp"
#include "qplan/checksum.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan {

namespace {

constexpr char kMagic[8] = {'Q', 'P', 'L', 'A', 'N', 'W', 'T', '1'};

template <class T>
void putLE(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFF));
}

template <class T>
T getLE(const std::string& in, std::size_t offset) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[offset + i])) << (8 * i);
  return static_cast<T>(v);
}

}  // namespace

void writeWeightsFile(const std::string& path, const WeightsFile& file) {
  std::string meta;
  for (const auto& [key, value] : file.metadata) {
    if (key.find_first_of("=\n") != std::string::npos || value.find('\n') != std::string::npos)
      throw Error("weights metadata key/value may not contain '=' or newlines: " + key);
    meta += key + "=" + value + "\n";
  }
  std::string bytes(kMagic, sizeof kMagic);
  putLE<std::uint32_t>(bytes, kWeightsFormatVersion);
  putLE<std::uint32_t>(bytes, static_cast<std::uint32_t>(meta.size()));
  bytes += meta;
  putLE<std::uint64_t>(bytes, file.values.size());
  for (double v : file.values) putLE<std::uint64_t>(bytes, bitsOf(v));
  putLE<std::uint64_t>(bytes, fnv1a64(bytes));

  writeFileAtomically(path, bytes);
}

WeightsFile readWeightsFile(const std::string& path, NonFiniteValues non_finite) {
  const std::string bytes =
      readInputFile(path, "weights file", InputKind::DataFile, kMaxDataFileBytes);
  auto bad = [&](const std::string& what) {
    return FileFormatError(path + ": not a valid qplan weights file: " + what);
  };
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw bad("missing the QPLANWT1 header");
  std::size_t pos = sizeof kMagic;
  const auto version = getLE<std::uint32_t>(bytes, pos);
  pos += 4;
  if (version != kWeightsFormatVersion)
    throw bad("format version " + std::to_string(version) + ", this qplan reads version " +
              std::to_string(kWeightsFormatVersion));
  const auto meta_size = getLE<std::uint32_t>(bytes, pos);
  pos += 4;
  if (bytes.size() < pos + meta_size + 16) throw bad("truncated metadata");
  const std::string meta = bytes.substr(pos, meta_size);
  pos += meta_size;
  const auto count = getLE<std::uint64_t>(bytes, pos);
  pos += 8;
  if (count > (bytes.size() - pos) / 8 || bytes.size() != pos + count * 8 + 8)
    throw bad("truncated or oversized parameter block (file has " + std::to_string(bytes.size()) +
              " bytes)");
  const auto stored = getLE<std::uint64_t>(bytes, bytes.size() - 8);
  if (stored != fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8)))
    throw bad("checksum mismatch (the file is corrupt)");

  WeightsFile file;
  std::istringstream lines(meta);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw bad("metadata line without '=': " + line);
    file.metadata[line.substr(0, eq)] = line.substr(eq + 1);
  }
  file.values.resize(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    file.values[i] = doubleFromBits(getLE<std::uint64_t>(bytes, pos + i * 8));
    if (non_finite == NonFiniteValues::Refuse && !std::isfinite(file.values[i]))
      throw NonFiniteError(path + ": parameter " + std::to_string(i) + " of " +
                           std::to_string(count) + " is " +
                           (std::isnan(file.values[i]) ? "nan"
                            : file.values[i] > 0       ? "inf"
                                                       : "-inf") +
                           "; weights must be finite");
  }
  if (!file.metadata.count("plugin")) throw bad("metadata has no 'plugin' entry");
  return file;
}

void expectMetadata(const WeightsFile& file, const std::string& path, const std::string& key,
                    const std::string& expected) {
  const auto it = file.metadata.find(key);
  const std::string got = it == file.metadata.end() ? "<missing>" : it->second;
  if (got != expected)
    throw FileFormatError(path + ": weights were saved with " + key + "=" + got +
                          ", but this policy has " + key + "=" + expected);
}

std::int64_t metadataCount(const WeightsFile& file, const std::string& path, const std::string& key,
                           std::int64_t fallback) {
  const auto it = file.metadata.find(key);
  if (it == file.metadata.end()) return fallback;
  std::size_t used = 0;
  std::int64_t value = -1;
  try {
    value = std::stoll(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || value < 0)
    throw FileFormatError(path + ": metadata " + key + " '" + it->second +
                          "' is not a non-negative integer");
  return value;
}

}  // namespace qplan
