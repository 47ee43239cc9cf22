#include "qplan/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan {

using Node = Params::Node;

namespace {

/// Values one config may expand to beyond one per byte of its text. Without
/// aliases every value takes at least one byte; yaml-cpp shares an aliased
/// node, but Params copies it at every alias, so ten lines of nested aliases
/// ("billion laughs") would otherwise become 10^9 values.
constexpr std::size_t kMaxAliasExpansion = std::size_t{1} << 16;

std::shared_ptr<Node> convert(const YAML::Node& y, const std::string& source,
                              const std::string& path, std::size_t& nodes_left) {
  if (nodes_left-- == 0)
    throw ConfigError(source + ": YAML aliases expand to more than " +
                      std::to_string(kMaxAliasExpansion) +
                      " values beyond one per byte of the file (at '" + path + "')");
  auto n = std::make_shared<Node>();
  n->source = source;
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
        n->items.push_back(convert(y[i], source, path + "[" + std::to_string(i) + "]", nodes_left));
      break;
    case YAML::NodeType::Map:
      n->kind = Node::Kind::Map;
      for (const auto& kv : y) {
        // `? [a, b]: 1` and `{x: 1}: 2` are valid YAML, but a config key is a
        // name: yaml-cpp's as<std::string>() would throw its own BadConversion.
        if (kv.first.IsSequence() || kv.first.IsMap())
          throw ConfigError(source + ":" + std::to_string(kv.first.Mark().line + 1) + ":" +
                            std::to_string(kv.first.Mark().column + 1) + ": " +
                            (path.empty() ? std::string("a key") : "a key of '" + path + "'") +
                            " must be a plain name, got a " +
                            (kv.first.IsSequence() ? "sequence" : "map"));
        const std::string key = kv.first.as<std::string>();
        if (n->find(key))
          throw ConfigError(source + ":" + std::to_string(kv.first.Mark().line + 1) +
                            ": duplicate key '" + key + "'");
        n->fields.emplace_back(
            key, convert(kv.second, source, path.empty() ? key : path + "." + key, nodes_left));
      }
      break;
  }
  return n;
}

void emit(YAML::Emitter& out, const Node& n) {
  switch (n.kind) {
    case Node::Kind::Null:
      out << YAML::Null;
      break;
    case Node::Kind::Scalar:
      if (n.quoted)
        out << YAML::DoubleQuoted << n.scalar;
      else
        out << n.scalar;
      break;
    case Node::Kind::Sequence:
      out << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : n.items) emit(out, *item);
      out << YAML::EndSeq;
      break;
    case Node::Kind::Map:
      out << YAML::BeginMap;
      for (const auto& [key, child] : n.fields) {
        out << YAML::Key << key << YAML::Value;
        emit(out, *child);
      }
      out << YAML::EndMap;
      break;
  }
}

}  // namespace

Params parseConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(source + ": expected a YAML map at the top level");
  std::size_t nodes_left = yaml_text.size() + kMaxAliasExpansion;
  return Params(convert(root, source, "", nodes_left));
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
  emit(out, *params.node());
  return std::string(out.c_str()) + "\n";
}

}  // namespace qplan

#include <filesystem>

namespace qplan {
std::string resolveConfigPath(const Params& params, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  const std::string& source = params.node()->source;
  if (source.empty() || !fs::exists(source)) return path;
  return (fs::path(source).parent_path() / path).lexically_normal().string();
}
}  // namespace qplan
