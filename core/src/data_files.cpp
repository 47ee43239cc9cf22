#include "qplan/data_files.hpp"

#include <dlfcn.h>

#include <filesystem>

#include "qplan/errors.hpp"

#ifndef QPLAN_LIB_TO_DATA_DIR
#error "QPLAN_LIB_TO_DATA_DIR (relative path from the library folder to the data folder) not set"
#endif

namespace qplan {

namespace fs = std::filesystem;

namespace {
// Any object inside libqplan_core: dladdr maps its address to the library file.
const char kAnchor = 0;
}  // namespace

std::string coreLibraryDirectory() {
  static const std::string dir = [] {
    Dl_info info{};
    if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr || *info.dli_fname == '\0')
      throw Error("cannot determine where libqplan_core is loaded from (dladdr failed)");
    return fs::absolute(fs::path(info.dli_fname)).lexically_normal().parent_path().string();
  }();
  return dir;
}

std::string pluginDirectory() {
  return (fs::path(coreLibraryDirectory()) / "qplan/plugins").string();
}

std::string dataDirectory() {
  return (fs::path(coreLibraryDirectory()) / QPLAN_LIB_TO_DATA_DIR).lexically_normal().string();
}

std::vector<std::string> dataSearchPath() {
  return {dataDirectory()};
}

std::string tryFindDataFile(const std::string& relative) {
  for (const auto& dir : dataSearchPath()) {
    const fs::path candidate = fs::path(dir) / relative;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return "";
}

std::string findDataFile(const std::string& relative) {
  std::string found = tryFindDataFile(relative);
  if (!found.empty()) return found;
  std::string searched;
  for (const auto& dir : dataSearchPath()) searched += (searched.empty() ? "" : ", ") + dir;
  throw Error("qplan data file '" + relative + "' not found; searched: " + searched +
              " (the data folder beside libqplan_core in " + coreLibraryDirectory() +
              "; is qplan installed completely?)");
}

}  // namespace qplan
