#include "qplan/params.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "params_node.hpp"
#include "qplan/errors.hpp"

namespace qplan {

using Node = ParamsNodeAccess::Node;

namespace {

std::string describe(const Node& n) {
  switch (n.kind) {
    case Node::Kind::Scalar:
      return "'" + n.scalar + "'";
    case Node::Kind::Sequence:
      return "a list";
    case Node::Kind::Map:
      return "a map";
    case Node::Kind::Null:
      return "nothing (null)";
  }
  return "?";
}

[[noreturn]] void typeError(const Node& n, const std::string& expected) {
  throw ConfigError(n.location() + ": " + n.path + ": expected " + expected + ", got " +
                    describe(n));
}

bool parseDouble(const Node& n, double& out) {
  if (n.kind != Node::Kind::Scalar || n.quoted || n.scalar.empty()) return false;
  const char* begin = n.scalar.c_str();
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  return errno == 0 && end != begin && *end == '\0' && std::isfinite(out);
}

bool parseInt(const Node& n, std::int64_t& out) {
  if (n.kind != Node::Kind::Scalar || n.quoted || n.scalar.empty()) return false;
  const char* begin = n.scalar.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (errno == 0 && end != begin && *end == '\0') {
    out = v;
    return true;
  }
  // Accept integral values written as 1e4 or 20000.0: configs copy numbers from papers.
  double d = 0;
  if (parseDouble(n, d) && std::floor(d) == d && std::fabs(d) < 9.0e15) {
    out = static_cast<std::int64_t>(d);
    return true;
  }
  return false;
}

bool parseBool(const Node& n, bool& out) {
  if (n.kind != Node::Kind::Scalar || n.quoted) return false;
  if (n.scalar == "true" || n.scalar == "True" || n.scalar == "TRUE") {
    out = true;
    return true;
  }
  if (n.scalar == "false" || n.scalar == "False" || n.scalar == "FALSE") {
    out = false;
    return true;
  }
  return false;
}

/// A text that reads back as `v`: the %g form of the fewest significant
/// digits (what the config as used and the range errors write: 30 is 3e+01),
/// or with `fewest_characters` the shortest such form (30, 1e+09), which the
/// read record shows.
std::string formatDouble(double v, bool fewest_characters = false) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string best = buf;
  for (int precision = 1; precision < 17; ++precision) {
    char shorter[64];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, v);
    if (std::strtod(shorter, nullptr) != v) continue;
    if (!fewest_characters) return shorter;
    if (std::strlen(shorter) < best.size()) best = shorter;
  }
  return best;
}

std::shared_ptr<Node> makeScalar(const std::string& text, bool quoted) {
  auto n = std::make_shared<Node>();
  n->kind = Node::Kind::Scalar;
  n->scalar = text;
  n->quoted = quoted;
  return n;
}

std::uint64_t nextLayer() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

/// Gives a subtree put into a map its path and layer; a node that already
/// names the file it came from keeps it.
void stampTree(Node& n, const std::string& source, const std::string& path, std::uint64_t layer) {
  if (n.source.empty()) n.source = source;
  n.path = path;
  n.layer = layer;
  for (auto& [key, child] : n.fields) stampTree(*child, source, joinParamsPath(path, key), layer);
  for (std::size_t i = 0; i < n.items.size(); ++i)
    stampTree(*n.items[i], source, path + "[" + std::to_string(i) + "]", layer);
}

void markUnread(Node& n) {
  n.used = false;
  for (auto& [key, child] : n.fields) markUnread(*child);
  for (auto& item : n.items) markUnread(*item);
}

std::shared_ptr<Node> deepCopy(const Node& n) {
  auto copy = std::make_shared<Node>(n);
  for (auto& [key, child] : copy->fields) child = deepCopy(*child);
  for (auto& item : copy->items) item = deepCopy(*item);
  return copy;
}

// ---- the types the read record names, and its text of a list default.
constexpr const char* kNumber = "number";
constexpr const char* kInteger = "integer";
constexpr const char* kBool = "bool";
constexpr const char* kString = "string";
constexpr const char* kIntegerList = "integer list";
constexpr const char* kStringList = "string list";
constexpr const char* kMap = "map";
constexpr const char* kMapList = "map list";

template <class T, class Format>
std::string listText(const std::vector<T>& items, Format&& format) {
  std::string text = "[";
  for (std::size_t i = 0; i < items.size(); ++i) text += (i ? ", " : "") + format(items[i]);
  return text + "]";
}

}  // namespace

namespace {
void putField(Node& map, const std::string& key, std::shared_ptr<Node> value,
              std::uint64_t layer = nextLayer()) {
  stampTree(*value, map.source, joinParamsPath(map.path, key), layer);
  const std::size_t i = map.indexOf(key);
  if (i != Node::kNoField)
    map.fields[i].second = std::move(value);
  else
    map.addField(key, std::move(value));
}
}  // namespace

Params::Params() : Params(std::string()) {}

Params::Params(std::string source) : node_(std::make_shared<Node>()) {
  node_->kind = Node::Kind::Map;
  node_->source = std::move(source);
}

Params::Params(std::shared_ptr<Node> node) : node_(std::move(node)) {}

bool Params::has(const std::string& key) const {
  return node_->find(key) != nullptr;
}

void Params::fail(const std::string& key, const std::string& what) const {
  const auto n = node_->find(key);
  // n->path is the key as the user wrote it, an alias included.
  if (n) throw ConfigError(n->location() + ": " + n->path + ": " + what);
  throw ConfigError(node_->location() + ": " + joinParamsPath(node_->path, key) + ": " + what);
}

void Params::declareAlias(const std::string& alias, const std::string& canonical) {
  Node& map = *node_;
  const std::size_t a = map.indexOf(alias);
  if (a == Node::kNoField) return;
  const std::size_t c = map.indexOf(canonical);
  if (c == Node::kNoField) {  // the node keeps its path: errors name the spelling the user chose
    map.renameField(a, canonical);
    return;
  }
  const auto alias_node = map.fields[a].second;
  const auto canonical_node = map.fields[c].second;
  if (alias_node->layer == canonical_node->layer)
    throw ConfigError(alias_node->location() + ": " + alias_node->path + " and " +
                      canonical_node->location() + ": " + canonical_node->path +
                      " are the same setting ('" + alias + "' is another name for '" + canonical +
                      "'): give only one");
  // Different layers: the later one overrides the earlier, which keeps its place.
  const bool alias_is_later = alias_node->layer > canonical_node->layer;
  const auto& earlier = alias_is_later ? canonical_node : alias_node;
  const auto& later = alias_is_later ? alias_node : canonical_node;
  std::shared_ptr<Node> result = later;
  if (earlier->kind == Node::Kind::Map && later->kind == Node::Kind::Map) {
    Params(earlier).merge(Params(later));
    result = earlier;
  }
  const auto keep = alias_is_later ? c : a;
  const auto drop = alias_is_later ? a : c;
  map.fields[keep].second = result;
  map.eraseField(drop);  // first: `keep` cannot take the canonical name while `drop` holds it
  const std::size_t kept = keep > drop ? keep - 1 : keep;
  if (map.fields[kept].first != canonical) map.renameField(kept, canonical);
}

namespace {
const Node& require(const Node& map, const std::string& key, const std::string& expected) {
  const auto n = map.find(key);
  if (!n)
    throw ConfigError(map.location() + ": " + (map.path.empty() ? "top level" : map.path) +
                      ": missing required key '" + key + "' (expected " + expected + ")");
  n->used = true;
  return *n;
}
}  // namespace

double Params::getDouble(const std::string& key) const {
  noteParamsRead(*node_, key, kNumber, nullptr);
  const Node& n = require(*node_, key, "a number");
  double v = 0;
  if (!parseDouble(n, v)) typeError(n, "a number");
  return v;
}

double Params::getDouble(const std::string& key, double fallback) {
  const std::string text = formatDouble(fallback, true);
  noteParamsRead(*node_, key, kNumber, &text);
  if (!has(key)) set(key, fallback);
  return getDouble(key);
}

std::int64_t Params::getInt(const std::string& key) const {
  noteParamsRead(*node_, key, kInteger, nullptr);
  const Node& n = require(*node_, key, "an integer");
  std::int64_t v = 0;
  if (!parseInt(n, v)) typeError(n, "an integer");
  return v;
}

std::int64_t Params::getInt(const std::string& key, std::int64_t fallback) {
  const std::string text = std::to_string(fallback);
  noteParamsRead(*node_, key, kInteger, &text);
  if (!has(key)) set(key, fallback);
  return getInt(key);
}

bool Params::getBool(const std::string& key) const {
  noteParamsRead(*node_, key, kBool, nullptr);
  const Node& n = require(*node_, key, "true or false");
  bool v = false;
  if (!parseBool(n, v)) typeError(n, "true or false");
  return v;
}

bool Params::getBool(const std::string& key, bool fallback) {
  const std::string text = fallback ? "true" : "false";
  noteParamsRead(*node_, key, kBool, &text);
  if (!has(key)) set(key, fallback);
  return getBool(key);
}

std::string Params::getString(const std::string& key) const {
  noteParamsRead(*node_, key, kString, nullptr);
  const Node& n = require(*node_, key, "a string");
  if (n.kind != Node::Kind::Scalar) typeError(n, "a string");
  return n.scalar;
}

std::string Params::getString(const std::string& key, const std::string& fallback) {
  const std::string text = fallback.empty() ? "\"\"" : fallback;
  noteParamsRead(*node_, key, kString, &text);
  if (!has(key)) set(key, fallback);
  return getString(key);
}

std::string Params::getChoice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  noteParamsRead(*node_, key, kString, &fallback, "one of: " + list);
  const std::string value = getString(key, fallback);
  for (const auto& c : choices)
    if (c == value) return value;
  typeError(*node_->find(key), "one of: " + list);
}

std::vector<std::int64_t> Params::getIntList(const std::string& key) const {
  noteParamsRead(*node_, key, kIntegerList, nullptr);
  const Node& n = require(*node_, key, "a list of integers");
  if (n.kind != Node::Kind::Sequence) typeError(n, "a list of integers");
  std::vector<std::int64_t> out;
  for (const auto& item : n.items) {
    std::int64_t v = 0;
    if (!parseInt(*item, v)) typeError(*item, "an integer");
    out.push_back(v);
  }
  return out;
}

std::vector<std::int64_t> Params::getIntList(const std::string& key,
                                             const std::vector<std::int64_t>& fallback) {
  const std::string text = listText(fallback, [](std::int64_t v) { return std::to_string(v); });
  noteParamsRead(*node_, key, kIntegerList, &text);
  if (!has(key)) set(key, fallback);
  return getIntList(key);
}

std::vector<std::string> Params::getStringList(const std::string& key,
                                               const std::vector<std::string>& fallback) {
  const std::string text = listText(fallback, [](const std::string& v) { return v; });
  noteParamsRead(*node_, key, kStringList, &text);
  if (!has(key)) set(key, fallback);
  const Node& n = require(*node_, key, "a string or a list of strings");
  if (n.kind == Node::Kind::Scalar) return {n.scalar};
  if (n.kind != Node::Kind::Sequence) typeError(n, "a string or a list of strings");
  std::vector<std::string> out;
  for (const auto& item : n.items) {
    if (item->kind != Node::Kind::Scalar) typeError(*item, "a string");
    out.push_back(item->scalar);
  }
  return out;
}

std::vector<Params> Params::getMapList(const std::string& key, const std::string& shorthand_key) {
  static const std::string kNone = "[]";
  noteParamsRead(*node_, key, kMapList, &kNone);
  if (!has(key)) set(key, std::vector<std::string>{});
  const std::string expected =
      shorthand_key.empty() ? std::string("a list of maps")
                            : "a list of maps or names (a name x means {" + shorthand_key + ": x})";
  const Node& n = require(*node_, key, expected);
  if (n.kind != Node::Kind::Sequence) typeError(n, expected);
  std::vector<Params> out;
  for (auto& item : node_->find(key)->items) {
    if (item->kind == Node::Kind::Scalar && !shorthand_key.empty()) {
      auto map = std::make_shared<Node>();
      map->kind = Node::Kind::Map;
      map->source = item->source;
      map->line = item->line;
      map->column = item->column;
      map->path = item->path;
      map->layer = item->layer;
      item->path = joinParamsPath(item->path, shorthand_key);
      map->addField(shorthand_key, item);
      item = map;
    }
    if (item->kind != Node::Kind::Map) typeError(*item, expected);
    if (node_->read_log && !item->read_log) item->read_log = node_->read_log;
    out.push_back(Params(item));
  }
  return out;
}

namespace {
/// child(key) without recording the read: the map's own keys are recorded.
std::shared_ptr<Node> childNode(const Node& map, const std::string& key) {
  const Node& n = require(map, key, "a map");
  if (n.kind != Node::Kind::Map) typeError(n, "a map");
  auto child = map.find(key);
  if (map.read_log && !child->read_log) child->read_log = map.read_log;
  return child;
}
}  // namespace

Params Params::child(const std::string& key) const {
  // A map that is there is described by its keys; one that is not is missing.
  if (!has(key)) noteParamsRead(*node_, key, kMap, nullptr);
  return Params(childNode(*node_, key));
}

Params Params::child(const std::string& key, bool create_if_missing) {
  if (!has(key) && create_if_missing) setChild(key, Params());
  return Params(childNode(*node_, key));
}

double Params::getDoubleIn(const std::string& key, double lo, double hi, double fallback) {
  const std::string text = formatDouble(fallback, true);
  noteParamsRead(*node_, key, kNumber, &text,
                 "[" + formatDouble(lo, true) + ", " + formatDouble(hi, true) + "]");
  const double v = getDouble(key, fallback);
  if (v < lo || v > hi)
    fail(key, "expected a number in [" + formatDouble(lo) + ", " + formatDouble(hi) + "], got " +
                  formatDouble(v));
  return v;
}

std::int64_t Params::getIntIn(const std::string& key, std::int64_t lo, std::int64_t hi,
                              std::int64_t fallback) {
  const std::string text = std::to_string(fallback);
  noteParamsRead(*node_, key, kInteger, &text,
                 "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const std::int64_t v = getInt(key, fallback);
  if (v < lo || v > hi)
    fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + std::to_string(v));
  return v;
}

Params& Params::set(const std::string& key, double value) {
  putField(*node_, key, makeScalar(formatDouble(value), false));
  return *this;
}
Params& Params::set(const std::string& key, std::int64_t value) {
  putField(*node_, key, makeScalar(std::to_string(value), false));
  return *this;
}
Params& Params::set(const std::string& key, bool value) {
  putField(*node_, key, makeScalar(value ? "true" : "false", false));
  return *this;
}
Params& Params::set(const std::string& key, const std::string& value) {
  putField(*node_, key, makeScalar(value, true));
  return *this;
}
Params& Params::set(const std::string& key, const std::vector<std::int64_t>& value) {
  auto seq = std::make_shared<Node>();
  seq->kind = Node::Kind::Sequence;
  for (auto v : value) seq->items.push_back(makeScalar(std::to_string(v), false));
  putField(*node_, key, seq);
  return *this;
}
Params& Params::set(const std::string& key, const std::vector<std::string>& value) {
  auto seq = std::make_shared<Node>();
  seq->kind = Node::Kind::Sequence;
  for (const auto& v : value) seq->items.push_back(makeScalar(v, true));
  putField(*node_, key, seq);
  return *this;
}
Params& Params::setChild(const std::string& key, const Params& value) {
  putField(*node_, key, deepCopy(*value.node_));
  return *this;
}

void Params::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + assignment + "': expected key.path=value");
  const std::string dotted = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  // Every level stores its whole dotted path, so a path of n keys costs n^2
  // bytes: 30000 keys in one 60 KB argument took a gigabyte.
  constexpr std::size_t kMaxOverrideKeys = 64;
  if (static_cast<std::size_t>(std::count(dotted.begin(), dotted.end(), '.')) >= kMaxOverrideKeys)
    throw ConfigError("override '" + dotted.substr(0, 80) + (dotted.size() > 80 ? "..." : "") +
                      "=...': more than " + std::to_string(kMaxOverrideKeys) + " keys in the path");
  Params map = *this;
  std::size_t start = 0;
  for (;;) {
    const auto dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (key.empty()) throw ConfigError("override '" + assignment + "': empty key in path");
    if (dot == std::string::npos) {
      if (value == "~") {  // YAML's null: remove the key, so its default applies
        map.erase(key);
        return;
      }
      std::shared_ptr<Node> leaf;
      if (value.size() >= 2 && value.front() == '[' && value.back() == ']') {
        leaf = std::make_shared<Node>();
        leaf->kind = Node::Kind::Sequence;
        std::stringstream items(value.substr(1, value.size() - 2));
        std::string item;
        while (std::getline(items, item, ','))
          if (!item.empty()) leaf->items.push_back(makeScalar(item, false));
      } else {
        leaf = makeScalar(value, false);
      }
      leaf->source = "--set " + assignment;
      putField(*map.node_, key, leaf);
      map.node_->find(key)->source = "--set " + assignment;
      return;
    }
    const auto existing = map.node_->find(key);
    if (existing && existing->kind != Node::Kind::Map)
      throw ConfigError("override '" + assignment + "': '" + key + "' is not a map");
    map = map.child(key, true);
    start = dot + 1;
  }
}

void Params::erase(const std::string& key) {
  const std::size_t i = node_->indexOf(key);
  if (i != Node::kNoField) node_->eraseField(i);
}

void Params::merge(const Params& overrides) {
  const std::uint64_t layer = nextLayer();  // one layer per level: keys given together share it
  overrides.node_->used = true;
  for (const auto& [key, incoming] : overrides.node_->fields) {
    incoming->used = true;
    const auto existing = node_->find(key);
    if (incoming->kind == Node::Kind::Null) {
      erase(key);
    } else if (existing && existing->kind == Node::Kind::Map && incoming->kind == Node::Kind::Map) {
      Params(existing).merge(Params(incoming));
    } else {
      // The copy is unread: whoever consumes this map must still read it.
      auto copy = deepCopy(*incoming);
      markUnread(*copy);
      putField(*node_, key, copy, layer);
    }
  }
}

std::vector<std::string> Params::keys() const {
  std::vector<std::string> out;
  for (const auto& [key, child] : node_->fields) out.push_back(key);
  return out;
}

const std::string& Params::path() const {
  return node_->path;
}
std::string Params::location() const {
  return node_->location();
}

namespace {
struct Unused {
  const Node* node;
  const Node* parent;
};
void collectUnused(const Node& map, std::vector<Unused>& unused) {
  for (const auto& [key, child] : map.fields) {
    if (!child->used)
      unused.push_back({child.get(), &map});
    else if (child->kind == Node::Kind::Map)
      collectUnused(*child, unused);
  }
}
}  // namespace

void Params::rejectUnusedKeys(const std::string& owner) const {
  std::vector<Unused> unused;
  collectUnused(*node_, unused);
  if (unused.empty()) return;
  // Linear in the config's size: each parent's known keys are listed once,
  // and only the first kMaxReported unknown keys are named.
  constexpr std::size_t kMaxReported = 20;
  std::map<const Node*, std::string> known_keys;
  std::ostringstream msg;
  for (std::size_t i = 0; i < unused.size() && i < kMaxReported; ++i) {
    if (i) msg << "\n";
    msg << unused[i].node->location() << ": " << unused[i].node->path << ": unknown key for "
        << owner;
    auto [it, inserted] = known_keys.try_emplace(unused[i].parent);
    if (inserted)
      for (const auto& [key, child] : unused[i].parent->fields)
        if (child->used) it->second += (it->second.empty() ? "" : ", ") + key;
    if (!it->second.empty()) msg << " (known keys here: " << it->second << ")";
  }
  if (unused.size() > kMaxReported)
    msg << "\n... and " << unused.size() - kMaxReported << " more unknown keys";
  throw ConfigError(msg.str());
}

Params Params::clone() const {
  return Params(deepCopy(*node_));
}

}  // namespace qplan
