// Params: the node tree's index and the operations hosts inspect a tree
// with (isMap, locationOf, markAllRead, forEachScalar, visit), and the read
// record (recordReads); the getters are in params.cpp.
#include <functional>

#include "params_node.hpp"

namespace qplan {

using Node = ParamsNodeAccess::Node;

std::size_t Node::indexOf(const std::string& key) const {
  if (fields.size() > kIndexFrom) {
    const auto it = index_.find(key);
    return it == index_.end() ? kNoField : it->second;
  }
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].first == key) return i;
  return kNoField;
}

std::shared_ptr<Node> Node::find(const std::string& key) const {
  const std::size_t i = indexOf(key);
  return i == kNoField ? nullptr : fields[i].second;
}

void Node::rebuildIndex() {
  index_.clear();
  if (fields.size() <= kIndexFrom) return;
  index_.reserve(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) index_.emplace(fields[i].first, i);
}

void Node::addField(std::string key, std::shared_ptr<Node> value) {
  fields.emplace_back(std::move(key), std::move(value));
  if (fields.size() == kIndexFrom + 1)
    rebuildIndex();
  else if (fields.size() > kIndexFrom + 1)
    index_.emplace(fields.back().first, fields.size() - 1);
}

void Node::eraseField(std::size_t position) {
  fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(position));
  rebuildIndex();
}

void Node::renameField(std::size_t position, std::string key) {
  if (fields.size() > kIndexFrom) {
    index_.erase(fields[position].first);
    index_.emplace(key, position);
  }
  fields[position].first = std::move(key);
}

std::string Node::location() const {
  std::string where = source.empty() ? std::string("<params>") : source;
  if (line > 0) where += ":" + std::to_string(line) + ":" + std::to_string(column);
  return where;
}

void noteParamsRead(const Node& map, const std::string& key, const char* type,
                    const std::string* fallback, std::string range) {
  if (!map.read_log) return;
  ParamsReadLog& log = *map.read_log;
  std::string path = joinParamsPath(map.path, key);
  const auto [it, inserted] = log.index.try_emplace(path, log.keys.size());
  if (!inserted) {
    Params::ReadKey& known = log.keys[it->second];
    if (known.range.empty()) known.range = std::move(range);
    return;
  }
  Params::ReadKey read;
  read.key = std::move(path);
  read.type = type;
  read.required = fallback == nullptr;
  if (fallback) read.fallback = *fallback;
  read.range = std::move(range);
  read.present = map.find(key) != nullptr;
  log.keys.push_back(std::move(read));
}

namespace {
/// Every map under `n` records into `log` unless it records already.
void shareReadLog(Node& n, const std::shared_ptr<ParamsReadLog>& log) {
  if (n.kind != Node::Kind::Map) return;
  if (!n.read_log) n.read_log = log;
  for (auto& [key, child] : n.fields) shareReadLog(*child, log);
}

}  // namespace

bool Params::isMap(const std::string& key) const {
  const auto n = node_->find(key);
  return n && n->kind == Node::Kind::Map;
}

std::string Params::locationOf(const std::string& key) const {
  const auto n = node_->find(key);
  return n ? n->location() : node_->location();
}

namespace {
void markRead(const Node& n) {
  n.used = true;
  for (const auto& [key, child] : n.fields) markRead(*child);
  for (const auto& item : n.items) markRead(*item);
}

using ScalarFn = std::function<void(const std::string&, const std::string&, bool)>;
void forEachScalarIn(const Node& map, const std::string& prefix, const ScalarFn& fn) {
  for (const auto& [key, child] : map.fields) {
    const std::string path = joinParamsPath(prefix, key);
    if (child->kind == Node::Kind::Map)
      forEachScalarIn(*child, path, fn);
    else if (child->kind == Node::Kind::Scalar)
      fn(path, child->scalar, child->quoted);
  }
}

void visitNode(const Node& n, Params::Visitor& visitor) {
  switch (n.kind) {
    case Node::Kind::Null:
      visitor.null();
      break;
    case Node::Kind::Scalar:
      visitor.scalar(n.scalar, n.quoted);
      break;
    case Node::Kind::Sequence:
      visitor.beginList();
      for (const auto& item : n.items) visitNode(*item, visitor);
      visitor.endList();
      break;
    case Node::Kind::Map:
      visitor.beginMap();
      for (const auto& [key, child] : n.fields) {
        visitor.key(key);
        visitNode(*child, visitor);
      }
      visitor.endMap();
      break;
  }
}
}  // namespace

void Params::markAllRead() const {
  markRead(*node_);
}

void Params::forEachScalar(const ScalarFn& fn) const {
  forEachScalarIn(*node_, "", fn);
}

void Params::visit(Visitor& visitor) const {
  visitNode(*node_, visitor);
}

void Params::recordReads() {
  if (!node_->read_log) node_->read_log = std::make_shared<ParamsReadLog>();
  shareReadLog(*node_, node_->read_log);
}

std::vector<Params::ReadKey> Params::readKeys() const {
  return node_->read_log ? node_->read_log->keys : std::vector<ReadKey>{};
}

}  // namespace qplan
