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

GridMap loadMapFile(const std::string& path, bool unknown_is_occupied) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".map") return loadMovingAiMap(path);
  if (ext == ".yaml" || ext == ".yml") return loadRosMap(path, unknown_is_occupied);
  if (ext == ".ppm") return loadOmplPpm(path).map;
  if (ext == ".txt") return loadOmplTextGrid(path).map;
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

}  // namespace qplan::maps
