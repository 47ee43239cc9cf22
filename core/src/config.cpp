#include "qplan/config.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "params_node.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan {

using Node = ParamsNodeAccess::Node;

namespace {

/// Bounds on what one document may expand to (docs/reliability.md). yaml-cpp
/// shares an aliased node instead of copying it, so a 10-line "billion laughs"
/// document loads quickly; the expansion happens here, node by node, and stops
/// at these bounds instead of exhausting memory. Without aliases a document
/// cannot hold more values than half its bytes, so the value bound is the
/// larger of kMinConfigNodes and that.
constexpr std::size_t kMinConfigNodes = std::size_t{1} << 16;
constexpr std::size_t kMaxConfigBytes = std::size_t{64} << 20;

struct Conversion {
  const std::string& source;
  std::size_t max_nodes;
  std::size_t nodes = 0;
  std::size_t bytes = 0;

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw ConfigError(source + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "") + ": " +
                      what);
  }
  void count(const YAML::Node& y, std::size_t bytes_added) {
    bytes += bytes_added;
    if (++nodes > max_nodes)
      fail(y.Mark(), "the document expands to more than " + std::to_string(max_nodes) +
                         " values (aliases expanding exponentially?)");
    if (bytes > kMaxConfigBytes)
      fail(y.Mark(), "the document expands to more than " + std::to_string(kMaxConfigBytes >> 20) +
                         " MiB of keys and values (aliases expanding exponentially?)");
  }
};

std::shared_ptr<Node> convert(const YAML::Node& y, const std::string& path, int depth,
                              Conversion& c) {
  if (depth > kMaxConfigDepth)
    c.fail(y.Mark(), "nesting deeper than " + std::to_string(kMaxConfigDepth) + " levels");
  auto n = std::make_shared<Node>();
  n->source = c.source;
  n->path = path;
  const YAML::Mark mark = y.Mark();
  if (mark.line >= 0) {
    n->line = mark.line + 1;
    n->column = mark.column + 1;
  }
  switch (y.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      n->kind = Node::Kind::Null;
      break;
    case YAML::NodeType::Scalar:
      n->kind = Node::Kind::Scalar;
      n->scalar = y.Scalar();
      n->quoted = y.Tag() == "!";
      break;
    case YAML::NodeType::Sequence:
      n->kind = Node::Kind::Sequence;
      for (std::size_t i = 0; i < y.size(); ++i)
        n->items.push_back(convert(y[i], path + "[" + std::to_string(i) + "]", depth + 1, c));
      break;
    case YAML::NodeType::Map:
      n->kind = Node::Kind::Map;
      for (const auto& kv : y) {
        if (!kv.first.IsScalar())
          c.fail(kv.first.Mark(), (path.empty() ? std::string("top level") : path) +
                                      ": keys must be plain scalars, found " +
                                      (kv.first.IsMap()        ? "a map"
                                       : kv.first.IsSequence() ? "a list"
                                                               : "null") +
                                      " as a key");
        const std::string& key = kv.first.Scalar();
        if (n->find(key)) c.fail(kv.first.Mark(), "duplicate key '" + key + "'");
        n->addField(key, convert(kv.second, path.empty() ? key : path + "." + key, depth + 1, c));
      }
      break;
  }
  c.count(y, n->scalar.size() + n->path.size());
  return n;
}

/// Writes a Params tree as YAML: lists in flow style, quoted strings double-quoted.
class YamlWriter final : public Params::Visitor {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  void beginMap() override { out_ << YAML::BeginMap; }
  void key(const std::string& key) override { out_ << YAML::Key << key << YAML::Value; }
  void endMap() override { out_ << YAML::EndMap; }
  void beginList() override { out_ << YAML::Flow << YAML::BeginSeq; }
  void endList() override { out_ << YAML::EndSeq; }
  void scalar(const std::string& text, bool quoted) override {
    if (quoted)
      out_ << YAML::DoubleQuoted << text;
    else
      out_ << text;
  }
  void null() override { out_ << YAML::Null; }

 private:
  YAML::Emitter& out_;
};

}  // namespace

Params parseConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own guard, "bad file"
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": nesting deeper than " +
                      std::to_string(kMaxConfigDepth) + " levels");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(source + ": expected a YAML map at the top level");
  Conversion conversion{source, std::max(kMinConfigNodes, yaml_text.size() / 2)};
  return ParamsNodeAccess::wrap(convert(root, "", 0, conversion));
}

namespace {
/// `including` is the config whose `base:` names `path` (null at the top):
/// a base file that cannot be read is reported at that `base:` key.
Params loadConfigFile(const std::string& path, int depth, const Params* including) {
  // A regular file of at most kMaxConfigFileBytes: a FIFO, a device
  // (/dev/zero) or a huge file would block or exhaust memory before parsing.
  std::string text;
  try {
    text = readInputFile(path, "config file", InputKind::Config, kMaxConfigFileBytes);
  } catch (const ConfigError& e) {
    if (including) including->fail("base", e.what());
    throw;
  }
  Params config = parseConfig(text, path);
  if (!config.has("base")) return config;
  constexpr int kMaxBaseDepth = 8;
  if (depth >= kMaxBaseDepth)
    config.fail("base",
                "more than " + std::to_string(kMaxBaseDepth) + " levels of base files (a cycle?)");
  const std::string base_path = resolveConfigPath(config, config.getString("base"));
  Params base = loadConfigFile(base_path, depth + 1, &config);
  config.erase("base");
  base.merge(config);
  return base;
}
}  // namespace

Params loadConfigFile(const std::string& path) {
  return loadConfigFile(path, 0, nullptr);
}

std::string toYaml(const Params& params) {
  YAML::Emitter out;
  YamlWriter writer(out);
  params.visit(writer);
  return std::string(out.c_str()) + "\n";
}

}  // namespace qplan

#include <filesystem>

namespace qplan {
std::string resolveConfigPath(const Params& params, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  const std::string& source = ParamsNodeAccess::node(params)->source;
  if (source.empty() || !fs::exists(source)) return path;
  return (fs::path(source).parent_path() / path).lexically_normal().string();
}
}  // namespace qplan
