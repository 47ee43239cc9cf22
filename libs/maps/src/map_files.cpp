// loadMapFile: picks the reader by file extension.
#include "qplan/maps/map_files.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "map_file_common.hpp"

namespace qplan::maps {

using namespace detail;

namespace fs = std::filesystem;

// ---------------------------------------------------------------- dispatch --

const char* toString(MapFormat format) {
  switch (format) {
    case MapFormat::MovingAi:
      return "MovingAI .map";
    case MapFormat::RosMapServer:
      return "ROS map_server YAML";
    case MapFormat::OmplPpm:
      return "OMPL maze PPM";
    case MapFormat::OmplTextGrid:
      return "OMPL text grid";
  }
  return "unknown map format";
}

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

std::optional<MapFormat> mapFormatByExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".map") return MapFormat::MovingAi;
  if (ext == ".yaml" || ext == ".yml") return MapFormat::RosMapServer;
  if (ext == ".ppm") return MapFormat::OmplPpm;
  if (ext == ".txt") return MapFormat::OmplTextGrid;
  return std::nullopt;
}

MapFormat mapFormatOf(const std::string& path) {
  if (const auto format = mapFormatByExtension(path)) return *format;
  const std::string ext = lowerExtension(path);
  std::string hint;
  if (ext == ".pgm")
    hint =
        " (a PGM needs its map_server YAML for resolution, origin and thresholds: pass the "
        ".yaml)";
  else if (ext == ".scen")
    hint = " (a .scen is a MovingAI scenario list, not a map: use loadMovingAiScenario)";
  fail(path, 0,
       "expected a map file ending in .map (MovingAI), .yaml/.yml (ROS map_server), .ppm (OMPL "
       "maze) or .txt (OMPL text grid), found " +
           (ext.empty() ? std::string("no extension") : show(ext)) + hint);
}

GridMap loadMapFile(const std::string& path, bool unknown_is_occupied) {
  switch (mapFormatOf(path)) {
    case MapFormat::MovingAi:
      return loadMovingAiMap(path);
    case MapFormat::RosMapServer:
      return loadRosMap(path, unknown_is_occupied);
    case MapFormat::OmplPpm:
      return loadOmplPpm(path).map;
    case MapFormat::OmplTextGrid:
      return loadOmplTextGrid(path).map;
  }
  fail(path, 0, "unknown map format");
}

}  // namespace qplan::maps
