#include "qplan/state_file.hpp"

#include <cstring>
#include <stdexcept>

#include "qplan/bit_cast.hpp"
#include "qplan/errors.hpp"

namespace qplan {

namespace {

constexpr const char* kKindKey = "state_file";
constexpr const char* kKindValue = "qplan checkpoint state 1";

}  // namespace

StateWriter::StateWriter(const std::string& plugin) {
  file_.metadata["plugin"] = plugin;
  file_.metadata[kKindKey] = kKindValue;
}

void StateWriter::putMeta(const std::string& key, const std::string& value) {
  if (!file_.metadata.emplace("v." + key, value).second)
    throw Error("state file: key '" + key + "' written twice");
}

void StateWriter::putInt(const std::string& key, std::int64_t value) {
  putMeta(key, std::to_string(value));
}
void StateWriter::putUint(const std::string& key, std::uint64_t value) {
  putMeta(key, std::to_string(value));
}
void StateWriter::putDouble(const std::string& key, double value) {
  putUint(key, bitsOf(value));
}
void StateWriter::putString(const std::string& key, const std::string& value) {
  putMeta(key, value);
}
void StateWriter::putRng(const std::string& key, const Rng& rng) {
  const Rng::State s = rng.state();
  putMeta(key, std::to_string(s[0]) + " " + std::to_string(s[1]) + " " + std::to_string(s[2]) +
                   " " + std::to_string(s[3]));
}
void StateWriter::putArray(const std::string& key, const double* data, std::size_t count) {
  putMeta("array." + key, std::to_string(file_.values.size()) + " " + std::to_string(count));
  file_.values.insert(file_.values.end(), data, data + count);
}
void StateWriter::write(const std::string& path) const {
  writeWeightsFile(path, file_);
}

StateReader::StateReader(const std::string& path, const std::string& plugin)
    : path_(path), file_(readWeightsFile(path, NonFiniteValues::Keep)) {
  const auto kind = file_.metadata.find(kKindKey);
  if (kind == file_.metadata.end() || kind->second != kKindValue)
    throw FileFormatError(path + ": not a qplan checkpoint state file (" + kKindKey + " is not '" +
                          kKindValue + "')");
  expectMetadata(file_, path, "plugin", plugin);
}

const std::string& StateReader::meta(const std::string& key) const {
  const auto it = file_.metadata.find("v." + key);
  if (it == file_.metadata.end())
    throw FileFormatError(path_ + ": checkpoint state has no '" + key + "'");
  return it->second;
}

namespace {
std::uint64_t parseUint(const std::string& text, const std::string& path, const std::string& key) {
  std::size_t used = 0;
  std::uint64_t v = 0;
  try {
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || text[0] == '-')
    throw FileFormatError(path + ": checkpoint state '" + key +
                          "' is not a non-negative integer: '" + text + "'");
  return v;
}
}  // namespace

std::int64_t StateReader::getInt(const std::string& key) const {
  const std::string& text = meta(key);
  std::size_t used = 0;
  std::int64_t v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw FileFormatError(path_ + ": checkpoint state '" + key + "' is not an integer: '" + text +
                          "'");
  return v;
}

std::uint64_t StateReader::getUint(const std::string& key) const {
  return parseUint(meta(key), path_, key);
}

double StateReader::getDouble(const std::string& key) const {
  return doubleFromBits(getUint(key));
}

std::string StateReader::getString(const std::string& key) const {
  return meta(key);
}

void StateReader::getRng(const std::string& key, Rng& rng) const {
  const std::string& text = meta(key);
  Rng::State s{};
  std::size_t pos = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t end = std::min(text.find(' ', pos), text.size());
    s[i] = parseUint(text.substr(pos, end - pos), path_, key);
    pos = end + 1;
    if (i < 3 && end == text.size())
      throw FileFormatError(path_ + ": checkpoint state '" + key + "' needs 4 words");
  }
  try {
    rng.setState(s);
  } catch (const std::invalid_argument& e) {
    throw FileFormatError(path_ + ": checkpoint state '" + key + "': " + e.what());
  }
}

std::vector<double> StateReader::getArray(const std::string& key,
                                          std::size_t expected_count) const {
  const std::string& text = meta("array." + key);
  const auto space = text.find(' ');
  if (space == std::string::npos)
    throw FileFormatError(path_ + ": checkpoint state array '" + key + "' is malformed");
  const std::uint64_t offset = parseUint(text.substr(0, space), path_, key);
  const std::uint64_t count = parseUint(text.substr(space + 1), path_, key);
  if (count != expected_count)
    throw FileFormatError(path_ + ": checkpoint state array '" + key + "' has " +
                          std::to_string(count) + " values, this configuration needs " +
                          std::to_string(expected_count));
  if (offset > file_.values.size() || count > file_.values.size() - offset)
    throw FileFormatError(path_ + ": checkpoint state array '" + key +
                          "' lies outside the value block");
  return {file_.values.begin() + static_cast<std::ptrdiff_t>(offset),
          file_.values.begin() + static_cast<std::ptrdiff_t>(offset + count)};
}

}  // namespace qplan
