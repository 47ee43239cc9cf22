// libFuzzer target: qplan::maps::loadOmplPpm (OMPL maze images, P3/P6 PPM).
#include "fuzz_support.hpp"
#include "qplan/maps/map_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const std::string path = writeScratch("input.ppm", asText(data, size));
  return expectOnlyQplanErrors([&] { (void)qplan::maps::loadOmplPpm(path); });
}
