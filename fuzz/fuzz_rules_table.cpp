// libFuzzer target: qplan::grid::RulesTable::parse (the Table-1 rules CSV),
// then a lookup of every sensor reading in the parsed table.
#include "fuzz_support.hpp"
#include "qplan/grid/action_masks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const std::string text(asText(data, size));
  return expectOnlyQplanErrors([&] {
    const auto table = qplan::grid::RulesTable::parse(text, "fuzz.csv");
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) (void)table.allowed({a, b, c});
  });
}
