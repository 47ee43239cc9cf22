#include "qplan/check/plugin_checks.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "check_support.hpp"
#include "qplan/config.hpp"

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
  return {"sensor", "environment", "policy", "replay_buffer", "feature_augmenter"};
}

const std::vector<Check>& checksFor(const std::string& kind) {
  static const std::map<std::string, std::vector<Check>> checks = {
      {"sensor", detail::sensorChecks()},
      {"environment", detail::environmentChecks()},
      {"policy", detail::policyChecks()},
      {"replay_buffer", detail::replayChecks()},
      {"feature_augmenter", detail::augmenterChecks()},
  };
  const auto it = checks.find(kind);
  if (it == checks.end())
    throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
  return it->second;
}

const Check& checkNamed(const std::string& kind, const std::string& name) {
  std::string names;
  for (const auto& c : checksFor(kind)) {
    if (c.name == name) return c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("no check named '" + name + "' for plugins of kind '" + kind +
                              "'; the checks are: " + names);
}

void preflight(const std::string& kind, const PluginUnderTest& plugin) {
  if (kind == "sensor") return detail::preflightSensor(plugin);
  if (kind == "environment") return detail::preflightEnvironment(plugin);
  if (kind == "policy") return detail::preflightPolicy(plugin);
  if (kind == "replay_buffer") return detail::preflightReplay(plugin);
  if (kind == "feature_augmenter") return detail::preflightAugmenter(plugin);
  throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
}

std::string configSectionPath(const std::string& kind) {
  if (kind == "sensor") return "environment.sensor";
  if (kind == "environment") return "environment";
  if (kind == "policy") return "policy";
  if (kind == "replay_buffer") return "replay";
  if (kind == "feature_augmenter") return "environment.augmenters";
  throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
}

namespace {
/// The `environment.augmenters` entry of `config` that runs augmenter `name`.
Params augmenterEntryFor(Params config, const std::string& name) {
  if (!config.has("environment"))
    throw ConfigError(config.location() +
                      ": environment: missing; a run of this config has no augmenters to check '" +
                      name + "' with (expected `environment: {augmenters: [" + name + "]}`)");
  Params environment = config.child("environment");
  std::string listed;
  for (Params entry : environment.getMapList("augmenters", "plugin")) {
    const std::string used = entry.getString("plugin");
    if (used == name) {
      Params params = entry.clone();
      params.erase("plugin");
      return params;
    }
    listed += (listed.empty() ? "" : ", ") + used;
  }
  throw ConfigError(
      environment.location() + ": augmenters: this config runs " +
      (listed.empty() ? std::string("no feature augmenter") : "the feature augmenters " + listed) +
      ", not '" + name + "'; give a config whose environment.augmenters lists '" + name + "'");
}
}  // namespace

Params configSectionFor(const std::string& kind, const std::string& name,
                        const std::string& config_path) {
  const std::string path = configSectionPath(kind);
  if (kind == "feature_augmenter") return augmenterEntryFor(loadConfigFile(config_path), name);
  Params section = loadConfigFile(config_path);
  std::string walked;
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    const std::string key = path.substr(start, dot - start);
    if (!section.has(key))
      throw ConfigError(section.location() + ": " + (walked.empty() ? key : walked + "." + key) +
                        ": missing; a run of this config has no " + kind + " section to check '" +
                        name + "' with (expected `" + path + ": {plugin: " + name + ", ...}`)");
    section = section.child(key);
    walked = walked.empty() ? key : walked + "." + key;
    start = dot + 1;
  }
  const std::string used = section.getString("plugin");
  if (used != name)
    section.fail("plugin", "this config runs the " + kind + " '" + used + "', not '" + name +
                               "'; check '" + used + "', or give a config that runs '" + name +
                               "'");
  Params params = section.clone();
  params.erase("plugin");
  return params;
}

ResolvedPlugin resolvePlugin(const std::string& plugin, std::vector<std::string> overrides,
                             const std::string& config_path, const PluginLoader& loader) {
  // A file is opened as given (relative to the current directory), never searched for.
  const bool is_file = isPluginPath(plugin);
  const std::string target = is_file ? std::filesystem::absolute(plugin).string() : plugin;
  ResolvedPlugin out{is_file ? PluginLoader::inspect(target) : loader.find(target),
                     {target, std::move(overrides), &loader}};
  const std::vector<std::string> kinds = checkedKinds();
  if (std::find(kinds.begin(), kinds.end(), out.info.kind) == kinds.end())
    throw PluginError("plugin '" + out.info.name + "' (" + out.info.path + ") is a " +
                      out.info.kind +
                      "; check-plugin checks sensors, environments, policies, replay buffers and "
                      "feature augmenters");
  if (!config_path.empty())
    out.target.params = configSectionFor(out.info.kind, out.info.name, config_path);
  return out;
}

std::vector<InjectedParam> injectedParams(const std::string& kind, const PluginUnderTest& plugin) {
  if (kind == "environment") return detail::injectedEnvironmentParams(plugin);
  if (kind == "replay_buffer") return detail::injectedReplayParams(plugin);
  return {};
}

namespace {
AllocationCounter g_allocation_counter;
}  // namespace

void installAllocationCounter(AllocationCounter counter) {
  g_allocation_counter = counter;
}

void configureOn(const std::string& kind, const PluginUnderTest& plugin, Params& params) {
  if (kind == "sensor") return detail::configureSensorOn(plugin, params);
  if (kind == "environment") return detail::configureEnvironmentOn(plugin, params);
  if (kind == "policy") return detail::configurePolicyOn(plugin, params);
  if (kind == "replay_buffer") return detail::configureReplayOn(plugin, params);
  if (kind == "feature_augmenter") return detail::configureAugmenterOn(plugin, params);
  throw std::invalid_argument("no checks for plugins of kind '" + kind + "'");
}

bool allocationCountingAvailable() {
  return g_allocation_counter.count && g_allocation_counter.set_counting;
}

std::string encodeResult(const CheckResult& result) {
  // One status letter, the message, a NUL: a cut-off report has no NUL.
  return std::string(1, toString(result.status)[0]) + result.message + '\0';
}

bool decodeResult(const std::string& bytes, CheckResult& result) {
  if (bytes.size() < 2 || bytes.back() != '\0') return false;
  const std::string message = bytes.substr(1, bytes.size() - 2);
  if (message.find('\0') != std::string::npos) return false;
  for (Status status : {Status::Pass, Status::Fail, Status::Skip})
    if (bytes[0] == toString(status)[0]) {
      result = {status, message};
      return true;
    }
  return false;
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

Params paramsOf(const PluginUnderTest& p) {
  Params params = p.params.clone();
  for (const auto& o : p.overrides) params.applyOverride(o);
  return params;
}

AllocationCount::AllocationCount() {
  if (!allocationCountingAvailable())
    QC_SKIP("allocation counting unavailable in this process (it runs in " << kAllocationChecker
                                                                           << ", and not under a "
                                                                              "sanitizer, which "
                                                                              "owns malloc)");
  start_ = g_allocation_counter.count();
  g_allocation_counter.set_counting(true);
}
AllocationCount::~AllocationCount() {
  g_allocation_counter.set_counting(false);
}
std::size_t AllocationCount::count() const {
  return g_allocation_counter.count() - start_;
}

Check makeAllocationCheck(std::string name, std::string description, CheckFn fn) {
  Check check = makeCheck(std::move(name), std::move(description), fn);
  check.counts_allocations = true;
  return check;
}

Params reparsed(const Params& effective) {
  return parseConfig(toYaml(effective), "effective.yaml");
}

std::vector<std::string> typedScalars(const Params& effective) {
  std::vector<std::string> out;
  effective.forEachScalar([&](const std::string& path, const std::string& s, bool quoted) {
    if (quoted) return;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    const bool number = !s.empty() && end && *end == '\0';
    if (number || s == "true" || s == "false") out.push_back(path);
  });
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
