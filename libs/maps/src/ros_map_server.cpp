// ROS map_server maps: the YAML metadata and its PGM image.
#include "qplan/maps/map_files.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string_view>

#include "map_file_common.hpp"
#include "qplan/errors.hpp"

namespace qplan::maps {

using namespace detail;

namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ YAML --

long long yamlLine(const YAML::Node& node, long long fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string yamlKind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return show(node.Scalar());
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
  }
  return "something else";
}

}  // namespace

// ---------------------------------------------------------- ROS map_server --

RosMapYaml loadRosMapYaml(const std::string& yaml_path) {
  const std::string text = readWholeFile(yaml_path, "ROS map yaml");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's guard reports only "bad file"
    fail(yaml_path, e.mark.line >= 0 ? e.mark.line + 1 : 0,
         "expected YAML, found nesting " + std::to_string(e.depth()) +
             " levels deep, over the parser's limit");
  } catch (const YAML::ParserException& e) {
    fail(yaml_path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "expected YAML, " + e.msg);
  } catch (const YAML::Exception& e) {
    fail(yaml_path, 0, std::string("expected YAML: ") + e.what());
  }
  static const char* kRequired[] = {"image",  "resolution",      "origin",
                                    "negate", "occupied_thresh", "free_thresh"};
  const std::string key_list =
      "image, resolution, origin, negate, occupied_thresh, free_thresh and optionally mode and "
      "map_type";
  if (!root.IsMap())
    fail(yaml_path, root.IsDefined() && !root.IsNull() ? yamlLine(root, 1) : 1,
         "expected a mapping with the map_server keys (" + key_list + "), found " + yamlKind(root));

  RosMapYaml out;
  try {
    std::vector<std::pair<std::string, YAML::Node>> values;
    std::vector<long long> key_lines;
    for (const auto& kv : root) {
      const long long key_line = yamlLine(kv.first, 0);
      if (!kv.first.IsScalar())
        fail(yaml_path, key_line, "expected a key name, found " + yamlKind(kv.first));
      const std::string key = kv.first.Scalar();
      const bool known =
          key == "mode" || key == "map_type" ||
          std::find_if(std::begin(kRequired), std::end(kRequired),
                       [&](const char* k) { return key == k; }) != std::end(kRequired);
      if (!known)
        fail(yaml_path, key_line, "unknown key " + show(key) + ", expected one of " + key_list);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i].first == key)
          fail(yaml_path, key_line,
               "duplicate key " + show(key) + " (first given on line " +
                   std::to_string(key_lines[i]) + ")");
      values.emplace_back(key, kv.second);
      key_lines.push_back(key_line);
    }
    auto find = [&](const std::string& key, long long& line) -> const YAML::Node* {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (values[i].first == key) {
          line = yamlLine(values[i].second, key_lines[i]);
          return &values[i].second;
        }
      return nullptr;
    };
    for (const char* key : kRequired) {
      long long ignored = 0;
      if (!find(key, ignored))
        fail(yaml_path, 0,
             std::string("missing key '") + key + "' (map_server needs " + key_list + ")");
    }
    auto number = [&](const YAML::Node& node, long long line, const std::string& what) {
      double v = 0.0;
      if (!node.IsScalar() || !parseDouble(trim(node.Scalar()), v) || !std::isfinite(v))
        fail(yaml_path, line, what + ": expected a finite number, found " + yamlKind(node));
      return v;
    };
    long long line = 0;

    const YAML::Node& image = *find("image", line);
    if (!image.IsScalar() || trim(image.Scalar()).empty())
      fail(yaml_path, line, "'image': expected the image file name, found " + yamlKind(image));
    out.image = image.Scalar();
    fs::path image_path(out.image);
    if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
    out.image_path = image_path.string();
    {
      std::error_code ec;
      const fs::file_status status = fs::status(image_path, ec);
      if (!fs::exists(status) || fs::is_directory(status))
        fail(yaml_path, line,
             "'image': expected an existing image file, found " + show(out.image) +
                 " (looked for " + out.image_path +
                 (fs::exists(status) ? ", a directory)" : ", no such file)"));
    }

    const YAML::Node& resolution = *find("resolution", line);
    out.resolution = number(resolution, line, "'resolution'");
    if (!(out.resolution > 0.0))
      fail(yaml_path, line,
           "'resolution': expected a cell size > 0 (metres per cell), found " +
               yamlKind(resolution));

    const YAML::Node& origin = *find("origin", line);
    if (!origin.IsSequence() || origin.size() != 3)
      fail(yaml_path, line,
           "'origin': expected [x, y, yaw], found " +
               (origin.IsSequence() ? "a sequence of " + std::to_string(origin.size()) + " items"
                                    : yamlKind(origin)));
    const char* origin_names[3] = {"'origin' x", "'origin' y", "'origin' yaw"};
    double origin_values[3] = {};
    for (std::size_t i = 0; i < 3; ++i)
      origin_values[i] =
          number(origin[i], yamlLine(origin[i], line), origin_names[static_cast<int>(i)]);
    out.origin_x = origin_values[0];
    out.origin_y = origin_values[1];
    out.origin_yaw = origin_values[2];
    if (out.origin_yaw != 0.0)
      fail(yaml_path, yamlLine(origin[2], line),
           "'origin' yaw: expected 0 (a GridMap is axis-aligned; rotated maps are not supported), "
           "found " +
               yamlKind(origin[2]));

    const YAML::Node& negate = *find("negate", line);
    {
      const std::string v = negate.IsScalar() ? std::string(trim(negate.Scalar())) : std::string();
      std::string lower = v;
      std::transform(lower.begin(), lower.end(), lower.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (lower == "0" || lower == "false")
        out.negate = false;
      else if (lower == "1" || lower == "true")
        out.negate = true;
      else
        fail(yaml_path, line, "'negate': expected 0, 1, true or false, found " + yamlKind(negate));
    }

    long long occ_line = 0, free_line = 0;
    const YAML::Node& occ = *find("occupied_thresh", occ_line);
    const YAML::Node& free_node = *find("free_thresh", free_line);
    out.occupied_thresh = number(occ, occ_line, "'occupied_thresh'");
    out.free_thresh = number(free_node, free_line, "'free_thresh'");
    if (out.occupied_thresh < 0.0 || out.occupied_thresh > 1.0)
      fail(yaml_path, occ_line,
           "'occupied_thresh': expected a probability in [0, 1], found " + yamlKind(occ));
    if (out.free_thresh < 0.0 || out.free_thresh > 1.0)
      fail(yaml_path, free_line,
           "'free_thresh': expected a probability in [0, 1], found " + yamlKind(free_node));
    if (out.free_thresh > out.occupied_thresh)
      fail(yaml_path, free_line,
           "'free_thresh': expected free_thresh <= occupied_thresh (" + yamlKind(occ) +
               "), found " + yamlKind(free_node));

    if (const YAML::Node* mode = find("mode", line)) {
      const std::string v = mode->IsScalar() ? std::string(trim(mode->Scalar())) : std::string();
      if (v == "trinary")
        out.mode = RosMapMode::Trinary;
      else if (v == "scale")
        out.mode = RosMapMode::Scale;
      else if (v == "raw")
        fail(yaml_path, line,
             "'mode': \"raw\" is not supported (its pixels are occupancy values, not colours); "
             "expected \"trinary\" or \"scale\"");
      else
        fail(yaml_path, line,
             "'mode': expected \"trinary\" or \"scale\", found " + yamlKind(*mode));
    }
    // nav2_map_server's map_type: "occupancy" (its occupancy-grid loader, the
    // only type with an image of free and occupied pixels). Other types (3-D,
    // elevation or point-cloud maps of nav2's experimental loaders) are no
    // occupancy grid, so they are refused rather than read as one.
    if (const YAML::Node* map_type = find("map_type", line)) {
      const std::string v =
          map_type->IsScalar() ? std::string(trim(map_type->Scalar())) : std::string();
      if (v != "occupancy")
        fail(yaml_path, line,
             "'map_type': expected \"occupancy\" (an occupancy-grid image, the only map type "
             "qplan reads), found " +
                 yamlKind(*map_type));
    }
  } catch (const YAML::Exception& e) {
    fail(yaml_path, e.mark.line >= 0 ? e.mark.line + 1 : 0, std::string("invalid YAML: ") + e.msg);
  }
  return out;
}

RosCell classifyRosPixel(int value, int maxval, const RosMapYaml& yaml) {
  if (maxval < 1 || value < 0 || value > maxval)
    throw Error("classifyRosPixel: value " + std::to_string(value) + " outside 0..maxval " +
                std::to_string(maxval));
  const double p = yaml.negate ? static_cast<double>(value) / maxval
                               : static_cast<double>(maxval - value) / maxval;
  if (p > yaml.occupied_thresh) return RosCell::Occupied;
  if (p < yaml.free_thresh) return RosCell::Free;
  return RosCell::Unknown;
}

GridMap loadRosMap(const std::string& yaml_path, bool unknown_is_occupied) {
  const RosMapYaml yaml = loadRosMapYaml(yaml_path);
  Pnm pnm;
  try {
    pnm = readPnm(yaml.image_path, "PGM", '2', '5', 1);
  } catch (const FileFormatError& e) {
    throw FileFormatError(std::string(e.what()) + " (the image of " + yaml_path + ")");
  }
  GridMap map(pnm.width, pnm.height, yaml.resolution,
              Eigen::Vector2d(yaml.origin_x, yaml.origin_y));
  for (int r = 0; r < pnm.height; ++r)
    for (int c = 0; c < pnm.width; ++c) {
      const int value = pnm.samples[static_cast<std::size_t>(r) * pnm.width + c];
      const RosCell cell = classifyRosPixel(value, pnm.maxval, yaml);
      const bool occupied =
          cell == RosCell::Occupied || (cell == RosCell::Unknown && unknown_is_occupied);
      if (occupied) map.setOccupied(c, pnm.height - 1 - r, true);
    }
  return map;
}

}  // namespace qplan::maps
