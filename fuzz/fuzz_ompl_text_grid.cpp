// libFuzzer target: qplan::maps::loadOmplTextGrid (OMPL's 2D text grid).
#include "fuzz_support.hpp"
#include "qplan/maps/map_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const std::string path = writeScratch("input.txt", asText(data, size));
  return expectOnlyQplanErrors([&] { (void)qplan::maps::loadOmplTextGrid(path); });
}
