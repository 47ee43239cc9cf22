// libFuzzer target: `--set` overrides, qplan::Params::applyOverride.
// Input: a YAML config (parseConfig), optionally followed by the line
// "#--- set ---" and one assignment key.path=value per line. Every assignment
// is applied in order, then every value of the result is read with each typed
// getter and the tree is written back as YAML, as `config.yaml` would be.
#include <string>

#include "fuzz_support.hpp"
#include "qplan/config.hpp"
#include "qplan/params.hpp"

namespace {

void readEverything(qplan::Params& params, int depth) {
  if (depth > 64) return;
  for (const std::string& key : params.keys()) {
    try {
      qplan::Params sub = params.child(key);
      readEverything(sub, depth + 1);
      continue;
    } catch (const qplan::Error&) {
    }
    qplan::fuzz::expectOnlyQplanErrors([&] { (void)params.getDouble(key); });
    qplan::fuzz::expectOnlyQplanErrors([&] { (void)params.getInt(key); });
    qplan::fuzz::expectOnlyQplanErrors([&] { (void)params.getBool(key); });
    qplan::fuzz::expectOnlyQplanErrors([&] { (void)params.getString(key); });
    qplan::fuzz::expectOnlyQplanErrors([&] { (void)params.getIntList(key); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qplan::fuzz;
  const Split parts = splitAt(asText(data, size), "#--- set ---");
  return expectOnlyQplanErrors([&] {
    qplan::Params config = qplan::parseConfig(std::string(parts.before), "fuzz.yaml");
    std::string_view rest = parts.after;
    while (!rest.empty()) {
      const auto eol = rest.find('\n');
      const std::string assignment(rest.substr(0, eol));
      rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
      expectOnlyQplanErrors([&] { config.applyOverride(assignment); });
    }
    readEverything(config, 0);
    (void)qplan::toYaml(config);
    config.rejectUnusedKeys("fuzz");
  });
}
