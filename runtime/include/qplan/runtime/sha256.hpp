#pragma once
// SHA-256 (FIPS 180-4), for the plugin files a run records (summary.json,
// docs/reliability.md "What a run records"). Pure functions, thread safe.
#include <string>
#include <string_view>

namespace qplan::runtime {

/// The SHA-256 of `bytes`, as 64 lower-case hex digits.
std::string sha256Hex(std::string_view bytes);
/// The SHA-256 of the file at `path`, read in blocks; throws qplan::Error
/// naming the file when it cannot be read.
std::string sha256OfFile(const std::string& path);

}  // namespace qplan::runtime
