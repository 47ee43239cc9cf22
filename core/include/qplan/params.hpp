#pragma once
// Params: the tree of plugin parameters, read from a YAML config (or built in
// code) and handed to configure(). Every value remembers where it came from,
// so that an error can name the file, the line and the key. Getters that take
// a default write the default back, so the tree ends up holding the effective
// configuration ("config as used").
//
// A key may have aliases (declareAlias): the paper's terse names stay
// accepted beside qplan's self-explaining ones. Reading resolves an alias to
// its canonical key, so the config as used names the canonical key, while
// errors still name the key and line the user wrote.
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace qplan {

class Params {
 public:
  /// An empty map, not tied to any file.
  Params();
  /// An empty map whose errors name `source` (a file path or a description).
  explicit Params(std::string source);

  // ---- aliases.
  /// Makes `alias` another spelling of `canonical` in this map; call it before
  /// reading `canonical`. An alias found here is renamed to `canonical`: the
  /// getters read it, it counts as used for rejectUnusedKeys, toYaml writes
  /// `canonical`, and errors keep naming the key and line the user wrote.
  /// Both spellings given in the same file (or in the same override) is a
  /// ConfigError naming both lines. When they come from different layers
  /// (a base file and the file over it, or a config and a --set override),
  /// the later one wins as an override of the same key would: a scalar
  /// replaces, maps deep-merge.
  void declareAlias(const std::string& alias, const std::string& canonical);

  // ---- reading: each throws ConfigError naming file:line, key and expectation.
  bool has(const std::string& key) const;
  double getDouble(const std::string& key) const;
  double getDouble(const std::string& key, double fallback);
  std::int64_t getInt(const std::string& key) const;
  std::int64_t getInt(const std::string& key, std::int64_t fallback);
  bool getBool(const std::string& key) const;
  bool getBool(const std::string& key, bool fallback);
  std::string getString(const std::string& key) const;
  std::string getString(const std::string& key, const std::string& fallback);
  /// A string that must be one of `choices`.
  std::string getChoice(const std::string& key, const std::vector<std::string>& choices,
                        const std::string& fallback);
  std::vector<std::int64_t> getIntList(const std::string& key) const;
  std::vector<std::int64_t> getIntList(const std::string& key,
                                       const std::vector<std::int64_t>& fallback);
  /// A scalar string or a list of strings, as a list.
  std::vector<std::string> getStringList(const std::string& key,
                                         const std::vector<std::string>& fallback);
  /// A list of maps, each a Params of its own (e.g. plugin sections); missing:
  /// an empty list, written back. With `shorthand_key`, a scalar item `x`
  /// stands for the map {shorthand_key: x} and is rewritten so in the tree.
  std::vector<Params> getMapList(const std::string& key, const std::string& shorthand_key = "");
  /// A nested map. Missing: throws. Use child(key, true) to create an empty one.
  Params child(const std::string& key) const;
  Params child(const std::string& key, bool create_if_missing);

  /// Like the getters' range checks: throws ConfigError unless lo <= v <= hi.
  double getDoubleIn(const std::string& key, double lo, double hi, double fallback);
  std::int64_t getIntIn(const std::string& key, std::int64_t lo, std::int64_t hi,
                        std::int64_t fallback);

  // ---- writing (for code-built configs and tests).
  Params& set(const std::string& key, double value);
  Params& set(const std::string& key, std::int64_t value);
  Params& set(const std::string& key, int value) { return set(key, std::int64_t{value}); }
  Params& set(const std::string& key, bool value);
  Params& set(const std::string& key, const std::string& value);
  Params& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
  Params& set(const std::string& key, const std::vector<std::int64_t>& value);
  Params& set(const std::string& key, const std::vector<std::string>& value);
  Params& setChild(const std::string& key, const Params& value);
  /// Command-line override "a.b.c=value": creates maps on the way; the value
  /// is typed by whichever getter reads it, as a YAML plain scalar would be.
  /// A value in [brackets] is a comma-separated list; "~" removes the key.
  /// Throws ConfigError.
  void applyOverride(const std::string& assignment);
  void erase(const std::string& key);
  /// Deep-merges `overrides` into this map: nested maps merge, anything else
  /// replaces, and a null removes the key. The overrides' nodes count as read.
  void merge(const Params& overrides);

  /// Keys of this map, in insertion order.
  std::vector<std::string> keys() const;
  /// Dotted path of this map inside its document, e.g. "policy.epsilon".
  const std::string& path() const;
  /// "file:line:col" of this map, or the source description.
  std::string location() const;
  /// Throws ConfigError naming every key of this map (recursively) that no
  /// getter read: a misspelt key must not be silently ignored.
  void rejectUnusedKeys(const std::string& owner) const;
  /// Deep copy, detached from this tree.
  Params clone() const;

  /// Error helper: "<location of key>: <path.key>: <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  struct Node;
  explicit Params(std::shared_ptr<Node> node);
  const std::shared_ptr<Node>& node() const { return node_; }

 private:
  std::shared_ptr<Node> node_;
};

/// The node tree behind Params; public so that the YAML reader and writer can
/// build and walk it, but no plugin needs it.
struct Params::Node {
  enum class Kind { Scalar, Sequence, Map, Null };
  Kind kind = Kind::Map;
  std::string scalar;
  bool quoted = false;
  std::vector<std::shared_ptr<Node>> items;
  /// A map's keys and values in insertion order. Read it and replace values
  /// freely; add, remove or rename keys only through addField, eraseField
  /// and renameField, which keep the key index in step.
  std::vector<std::pair<std::string, std::shared_ptr<Node>>> fields;
  std::string source;  // file path
  int line = 0;        // 1-based, 0 when unknown
  int column = 0;
  std::string path;  // dotted path from the document root, as the user spelt it
  mutable bool used = false;
  /// Which write put this node here: 0 for a parsed document, a fresh number
  /// for each set(), setChild(), applyOverride() and merge() level. Two
  /// spellings of one key in the same layer were given together (an error);
  /// in different layers the higher one is the later override.
  std::uint64_t layer = 0;

  /// The value of `key`, or null. O(1) on average: maps of more than a few
  /// keys keep a hash index beside `fields` (a config with 100k keys parses
  /// in linear time).
  std::shared_ptr<Node> find(const std::string& key) const;
  /// Position of `key` in fields, or kNoField.
  static constexpr std::size_t kNoField = static_cast<std::size_t>(-1);
  std::size_t indexOf(const std::string& key) const;
  /// Appends a key that is not in the map yet.
  void addField(std::string key, std::shared_ptr<Node> value);
  void eraseField(std::size_t position);
  /// Renames the key at `position` to one that is not in the map yet.
  void renameField(std::size_t position, std::string key);
  std::string location() const;

 private:
  void rebuildIndex();
  /// key -> position in fields; empty while the map has at most kIndexFrom
  /// keys (a linear scan is faster there and costs no memory).
  static constexpr std::size_t kIndexFrom = 8;
  std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace qplan
