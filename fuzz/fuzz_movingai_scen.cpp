// libFuzzer target: qplan::maps::loadMovingAiScenario (MovingAI .scen).
// Input: a .scen, optionally followed by the line "#--- map ---" and a .map;
// with a map that loads, the rows are also checked against it (the overload
// that takes the map), and octileShortestPath runs on every row as the
// benchmark does.
#include "fuzz_support.hpp"
#include "qplan/maps/map_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const Split parts = splitAt(asText(data, size), "#--- map ---");
  const std::string scen_path = writeScratch("input.scen", parts.before);
  expectOnlyQplanErrors([&] { (void)qplan::maps::loadMovingAiScenario(scen_path); });
  if (!parts.found) return 0;
  const std::string map_path = writeScratch("input.map", parts.after);
  return expectOnlyQplanErrors([&] {
    const qplan::GridMap map = qplan::maps::loadMovingAiMap(map_path);
    for (const auto& row : qplan::maps::loadMovingAiScenario(scen_path, map))
      (void)qplan::maps::octileShortestPath(map, row.start, row.goal);
  });
}
