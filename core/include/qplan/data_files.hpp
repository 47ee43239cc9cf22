#pragma once
// Where an installed (or built) qplan keeps its plugins and data, found at run
// time relative to the loaded libqplan_core.so, so that a prefix (or a build
// tree) can be moved anywhere. The layout, the same in the build tree:
//
//   <libdir>/libqplan_core.so.*     the folder this library was loaded from
//   <libdir>/qplan/plugins/         the default plugin folder
//   <datadir>/qplan/                data: rules/table1.csv, report/make_report.py,
//                                   tools/ompl_benchmark_statistics.py
//
// <datadir>/qplan is reached from <libdir> by a relative path fixed at
// configure time (../share/qplan for the default GNU layout).
#include <string>
#include <vector>

namespace qplan {

/// The folder holding the loaded libqplan_core shared object (dladdr), absolute
/// and lexically normalised. Throws qplan::Error if it cannot be determined.
std::string coreLibraryDirectory();

/// <coreLibraryDirectory()>/qplan/plugins.
std::string pluginDirectory();

/// <coreLibraryDirectory()>/../share/qplan (or the configured equivalent).
std::string dataDirectory();

/// The folders findDataFile searches, in order (today: dataDirectory()).
std::vector<std::string> dataSearchPath();

/// The first existing `<folder>/<relative>` over dataSearchPath(), or "" if none.
std::string tryFindDataFile(const std::string& relative);

/// As tryFindDataFile, but throws qplan::Error naming the file and every folder
/// searched when it is not found.
std::string findDataFile(const std::string& relative);

}  // namespace qplan
