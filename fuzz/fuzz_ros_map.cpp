// libFuzzer target: qplan::maps::loadRosMap (ROS map_server YAML + PGM).
// Input: the YAML, optionally followed by the line "#--- image.pgm ---" and the
// image bytes, written as map.yaml and image.pgm (the seed corpus's YAMLs say
// `image: image.pgm`). Loads with unknown cells occupied and free.
#include "fuzz_support.hpp"
#include "qplan/maps/map_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const Split parts = splitAt(asText(data, size), "#--- image.pgm ---");
  const std::string yaml_path = writeScratch("map.yaml", parts.before);
  writeScratch("image.pgm", parts.after);
  expectOnlyQplanErrors([&] { (void)qplan::maps::loadRosMap(yaml_path, true); });
  return expectOnlyQplanErrors([&] { (void)qplan::maps::loadRosMap(yaml_path, false); });
}
