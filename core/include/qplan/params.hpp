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
#include <functional>
#include <memory>
#include <string>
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
  /// Deep copy, detached from this tree (reads of it are recorded with this
  /// tree's, see recordReads).
  Params clone() const;

  /// Error helper: "<location of key>: <path.key>: <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  // ---- inspecting the tree (for hosts: the runtime, the checks).
  /// True when `key` is present and holds a map.
  bool isMap(const std::string& key) const;
  /// "file:line:col" of the value of `key`; location() when `key` is absent.
  std::string locationOf(const std::string& key) const;
  /// Marks this map and everything under it as read, so that
  /// rejectUnusedKeys accepts it (a free-form section, or one checked later).
  void markAllRead() const;
  /// Calls `fn(path, text, quoted)` for every scalar of this map and of the
  /// maps under it (not those inside lists), in document order; `path` is
  /// dotted and relative to this map, `quoted` is true for a quoted string.
  void forEachScalar(const std::function<void(const std::string& path, const std::string& text,
                                              bool quoted)>& fn) const;

  /// Receives a map's tree, in document order, from visit().
  class Visitor {
   public:
    virtual ~Visitor() = default;
    virtual void beginMap() = 0;
    /// A key of the map being visited; its value follows.
    virtual void key(const std::string& key) = 0;
    virtual void endMap() = 0;
    virtual void beginList() = 0;
    virtual void endList() = 0;
    /// A scalar as written; `quoted` for a quoted string (never a number or a bool).
    virtual void scalar(const std::string& text, bool quoted) = 0;
    virtual void null() = 0;
  };
  /// Walks this map (beginMap ... endMap) with `visitor`; marks nothing read.
  void visit(Visitor& visitor) const;

  // ---- recording what is read (`qplan plugins --params`, docs/plugins.md).
  /// A key a getter read after recordReads().
  struct ReadKey {
    std::string key;  ///< dotted path in its document, e.g. "greedy_probability.start"
    /// number, integer, bool, string, integer list, string list; map: child() found none.
    std::string type;
    bool required = false;  ///< read by a getter without a default
    /// The getter's default as YAML text: a number in its shortest form (30,
    /// 1e-08), a string as is ("" when empty), a list as [a, b]; empty when
    /// required.
    std::string fallback;
    /// What a bounded getter declares: "[lo, hi]" or "one of: a, b, c"; else empty.
    std::string range;
    bool present = false;  ///< whether the key was there when it was first read
  };
  /// Records, from now on, every key a getter reads from this map or from a
  /// map reached from it through child() or clone(), each once, first read
  /// first (a later read of a key adds only a range it lacked). What the
  /// getters return and write is unchanged.
  void recordReads();
  /// The record of this tree so far; empty when recordReads() was not called.
  std::vector<ReadKey> readKeys() const;

 private:
  struct Node;  // the tree, private to core (core/src/params_node.hpp)
  friend struct ParamsNodeAccess;
  explicit Params(std::shared_ptr<Node> node);
  std::shared_ptr<Node> node_;
};

}  // namespace qplan
