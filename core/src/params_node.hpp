#pragma once
// The node tree behind Params, private to core: params.cpp and the YAML
// reader and writer (config.cpp) build and walk it; nothing else sees it.
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "qplan/params.hpp"

namespace qplan {

/// What recordReads() collects, shared by every node of the recorded tree.
struct ParamsReadLog {
  std::vector<Params::ReadKey> keys;
  std::unordered_map<std::string, std::size_t> index;  // key -> position in keys
};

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
  /// Where getters on this map record what they read (recordReads); null
  /// when nothing records. A map reached through child() inherits it.
  std::shared_ptr<ParamsReadLog> read_log;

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

/// "parent.key", or "key" at the top.
inline std::string joinParamsPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// Core's access to the tree of a Params (the type and constructor are
/// private to every other user).
struct ParamsNodeAccess {
  using Node = Params::Node;
  static const std::shared_ptr<Node>& node(const Params& params) { return params.node_; }
  static Params wrap(std::shared_ptr<Node> node) { return Params(std::move(node)); }
};

/// Records a read of `key` of `map` when its tree records (recordReads):
/// with the getter's default as text, or as required when `fallback` is
/// null. The first read of a key is kept (a getter that delegates to another
/// records before it); a later one adds only a range the first lacked.
void noteParamsRead(const ParamsNodeAccess::Node& map, const std::string& key, const char* type,
                    const std::string* fallback, std::string range = {});

}  // namespace qplan
