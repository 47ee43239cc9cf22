// libFuzzer target: qplan::readWeightsFile (the QPLANWT1 parameter file).
// Each input is read twice: as given, and with its last 8 bytes replaced by
// the FNV-1a checksum of the rest, so that mutations reach the metadata and
// parameter parsing behind the checksum test.
#include <cstring>

#include "fuzz_support.hpp"
#include "qplan/checksum.hpp"
#include "qplan/weights_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const std::string raw(asText(data, size));
  const std::string path = writeScratch("input.qpw", raw);
  expectOnlyQplanErrors([&] { (void)qplan::readWeightsFile(path); });
  if (raw.size() < 8) return 0;
  std::string fixed = raw;
  // The layout: FNV-1a 64 over every byte before it, little endian.
  const std::uint64_t sum = qplan::fnv1a64(std::string_view(fixed).substr(0, fixed.size() - 8));
  for (int i = 0; i < 8; ++i)
    fixed[fixed.size() - 8 + i] = static_cast<char>((sum >> (8 * i)) & 0xFF);
  writeScratch("input.qpw", fixed);
  return expectOnlyQplanErrors([&] { (void)qplan::readWeightsFile(path); });
}
