#include "qplan/check/plugin_checks.hpp"

#include <stdlib.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

#include "check_support.hpp"
#include "qplan/check/allocation_counter.hpp"

namespace qplan::check {

const char* toString(Status status) {
  switch (status) {
    case Status::Pass:
      return "PASS";
    case Status::Fail:
      return "FAIL";
    case Status::Skip:
      return "SKIP";
  }
  return "?";
}

bool isPluginPath(const std::string& plugin) {
  return plugin.find('/') != std::string::npos ||
         (plugin.size() >= 3 && plugin.compare(plugin.size() - 3, 3, ".so") == 0);
}

std::vector<std::string> checkedKinds() {
  return {"sensor", "environment", "policy", "replay_buffer"};
}

const std::vector<Check>& checksFor(const std::string& kind) {
  static const std::map<std::string, std::vector<Check>> checks = {
      {"sensor", detail::sensorChecks()},
      {"environment", detail::environmentChecks()},
      {"policy", detail::policyChecks()},
      {"replay_buffer", detail::replayChecks()},
  };
  const auto it = checks.find(kind);
  if (it == checks.end())
    throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
  return it->second;
}

void preflight(const std::string& kind, const PluginUnderTest& plugin) {
  if (kind == "sensor") return detail::preflightSensor(plugin);
  if (kind == "environment") return detail::preflightEnvironment(plugin);
  if (kind == "policy") return detail::preflightPolicy(plugin);
  if (kind == "replay_buffer") return detail::preflightReplay(plugin);
  throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
}

bool allocationCountingAvailable() {
  return kCanCountAllocations;
}

namespace detail {

void Context::fail(const std::string& message) {
  ++failures_;
  if (messages_.size() >= kKeptMessages) return;
  std::string text;
  for (const auto& t : trace_) text += t + ": ";
  messages_.push_back(text + message);
}

CheckResult Context::result() const {
  if (failures_ == 0) return {Status::Pass, ""};
  std::string text;
  for (const auto& m : messages_) text += (text.empty() ? "" : "; ") + m;
  const long more = failures_ - static_cast<long>(messages_.size());
  if (more > 0) text += "; and " + std::to_string(more) + " more failure" + (more > 1 ? "s" : "");
  return {Status::Fail, text};
}

Check makeCheck(std::string name, std::string description, CheckFn fn) {
  return {std::move(name), std::move(description), [fn](const PluginUnderTest& p) {
            Context ctx;
            try {
              fn(ctx, p);
            } catch (const Fatal&) {
              // recorded already
            } catch (const Skipped& s) {
              if (!ctx.failed()) return CheckResult{Status::Skip, s.reason};
            } catch (const std::exception& e) {
              ctx.fail(std::string("unexpected exception: ") + e.what());
            } catch (...) {
              ctx.fail("unexpected exception of unknown type");
            }
            return ctx.result();
          }};
}

std::string displayName(const std::string& plugin) {
  return isPluginPath(plugin) ? PluginLoader::inspect(plugin).name : plugin;
}

const PluginLoader& loaderOf(const PluginUnderTest& p) {
  if (!p.loader) throw std::invalid_argument("PluginUnderTest::loader is not set");
  return *p.loader;
}

bool bitEqual(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool bitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
bool bitEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

Params paramsFrom(const std::vector<std::string>& overrides) {
  Params p("check-plugin params");
  for (const auto& o : overrides) p.applyOverride(o);
  return p;
}

Params reparsed(const Params& effective) {
  return parseConfig(toYaml(effective), "effective.yaml");
}

namespace {
void collectTypedScalars(const Params::Node& map, const std::string& prefix,
                         std::vector<std::string>& out) {
  for (const auto& [key, child] : map.fields) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (child->kind == Params::Node::Kind::Map) {
      collectTypedScalars(*child, path, out);
    } else if (child->kind == Params::Node::Kind::Scalar && !child->quoted) {
      const std::string& s = child->scalar;
      char* end = nullptr;
      std::strtod(s.c_str(), &end);
      const bool number = !s.empty() && end && *end == '\0';
      if (number || s == "true" || s == "false") out.push_back(path);
    }
  }
}
}  // namespace

std::vector<std::string> typedScalars(const Params& effective) {
  std::vector<std::string> out;
  collectTypedScalars(*effective.node(), "", out);
  return out;
}

std::string configErrorOf(Context& ctx, const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ctx.fail(std::string("expected a ConfigError, got: ") + e.what());
    return {};
  }
  ctx.fail("expected a ConfigError, nothing was thrown");
  return {};
}

void expectUnknownKeyRejected(Context& ctx, Params params, const std::string& name,
                              const ConfigureFn& configure) {
  params.set("definitely_not_a_key", 1);
  const std::string msg = configErrorOf(ctx, [&] { configure(params); });
  QC_EXPECT(contains(msg, "definitely_not_a_key"),
            "the error does not name the key 'definitely_not_a_key': " << msg);
  QC_EXPECT(contains(msg, name), "the error does not name the plugin '" << name << "': " << msg);
}

void expectWronglyTypedScalarsRejected(Context& ctx, const Params& effective,
                                       const ConfigureFn& configure) {
  const auto keys = typedScalars(effective);
  // A plugin without parameters (a scripted policy, say) has nothing to mistype.
  if (keys.empty()) QC_SKIP("the effective configuration has no number or boolean");
  for (const auto& key : keys) {
    const Context::Trace trace(ctx, key + "=not_a_number");
    Params params = reparsed(effective);
    params.applyOverride(key + "=not_a_number");
    const std::string msg = configErrorOf(ctx, [&] { configure(params); });
    QC_EXPECT(contains(msg, key), "the error does not name the key: " << msg);
  }
}

GridMap randomMap(Rng& rng, int width, int height, double density) {
  GridMap map(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) map.setOccupied(x, y, rng.bernoulli(density));
  return map;
}

GridCell randomFreeCell(Rng& rng, const GridMap& map) {
  for (;;) {
    const GridCell c{rng.uniformInt(0, map.width() - 1), rng.uniformInt(0, map.height() - 1)};
    if (!map.occupied(c)) return c;
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

}  // namespace detail
}  // namespace qplan::check
