#pragma once
// TempDir: a fresh, empty folder for scratch files, removed with everything in
// it at the end of its scope (check-plugin's save/load checks, the tests).
// Header-only.
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "qplan/errors.hpp"

namespace qplan {

class TempDir {
 public:
  /// Creates `prefix` + "_XXXXXX" (mkdtemp: a new name, mode 0700) in
  /// std::filesystem::temp_directory_path() (TMPDIR, else /tmp). Throws Error
  /// naming the pattern and the reason when it cannot.
  explicit TempDir(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw Error("cannot create a temporary folder " + pattern + ": " + std::strerror(errno));
    path_ = pattern;
  }
  /// Removes the folder and its contents (errors ignored: never throws).
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// path() / name, as a string.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace qplan
