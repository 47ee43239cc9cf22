// libFuzzer target: qplan::loadConfigFile with `base:` inheritance.
// Input: the main config, optionally followed by the line "#--- base.yaml ---"
// and a second file. Both are written to the scratch folder as main.yaml and
// base.yaml, so `base: base.yaml` in the main part loads the second part.
#include "fuzz_support.hpp"
#include "qplan/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const Split parts = splitAt(asText(data, size), "#--- base.yaml ---");
  const std::string main_path = writeScratch("main.yaml", parts.before);
  writeScratch("base.yaml", parts.after);
  return expectOnlyQplanErrors([&] {
    const qplan::Params config = qplan::loadConfigFile(main_path);
    (void)qplan::toYaml(config);
  });
}
