#include "crowd_episode.hpp"

#include <nlohmann/json.hpp>

#include "qplan/errors.hpp"
#include "qplan/runtime/episode_dump.hpp"

namespace qplan::app {

namespace {

using nlohmann::json;

/// Reads the "crowd" record of one dump line; every error names the line and key.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw FileFormatError(source_ + ": " + key + ": " + what);
  }
  const json& member(const json& object, const std::string& key, const std::string& name) const {
    if (!object.is_object()) fail(key, "expected an object");
    const auto it = object.find(name);
    if (it == object.end()) fail(key + "." + name, "missing key");
    return *it;
  }
  double number(const json& value, const std::string& key) const {
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      fail(key, "expected a finite number, got " + value.dump());
    return value.get<double>();
  }
  /// A number > 0 (`strict`) or >= 0.
  double nonNegative(const json& value, const std::string& key, bool strict = false) const {
    const double v = number(value, key);
    if (strict ? !(v > 0.0) : !(v >= 0.0))
      fail(key,
           std::string("expected a number ") + (strict ? "> 0" : ">= 0") + ", got " + value.dump());
    return v;
  }
  std::vector<double> numbers(const json& value, const std::string& key, std::size_t n) const {
    if (!value.is_array() || value.size() != n)
      fail(key, "expected a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(number(value[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  const json& list(const json& value, const std::string& key) const {
    if (!value.is_array()) fail(key, "expected a list");
    return value;
  }

 private:
  std::string source_;
};

CrowdEpisode parseEpisode(const std::string& line, const std::string& source) {
  const Reader r(source);
  json episode;
  try {
    episode = json::parse(line);
  } catch (const json::parse_error& e) {
    throw FileFormatError(source + ": not JSON: " + e.what());
  }
  if (!episode.is_object()) throw FileFormatError(source + ": not a JSON object");
  CrowdEpisode ep;
  ep.source = source;
  const auto seed = episode.find("seed");
  ep.seed = seed == episode.end() ? "?" : seed->dump();
  const auto outcome = episode.find("outcome");
  ep.outcome = outcome != episode.end() && outcome->is_string() ? outcome->get<std::string>() : "?";
  if (!episode.contains("crowd"))
    throw FileFormatError(source +
                          ": no \"crowd\" record (not a crowd_env episode; docs/crowd.md)");
  const json& c = episode["crowd"];
  ep.dt = r.nonNegative(r.member(c, "crowd", "dt"), "crowd.dt", true);
  const json& robot = r.member(c, "crowd", "robot");
  ep.robot_radius = r.nonNegative(r.member(robot, "crowd.robot", "radius"), "crowd.robot.radius");
  const auto goal = r.numbers(r.member(robot, "crowd.robot", "goal"), "crowd.robot.goal", 2);
  ep.goal = {goal[0], goal[1]};
  ep.goal_tolerance =
      r.nonNegative(r.member(robot, "crowd.robot", "goal_tolerance"), "crowd.robot.goal_tolerance");
  const json& walls = r.list(r.member(c, "crowd", "walls"), "crowd.walls");
  for (std::size_t j = 0; j < walls.size(); ++j) {
    const std::string key = "crowd.walls[" + std::to_string(j) + "]";
    const auto w = r.numbers(walls[j], key, 4);
    if (w[0] > w[2] || w[1] > w[3]) r.fail(key, "expected [xmin, ymin, xmax, ymax]");
    ep.walls.push_back({w[0], w[1], w[2], w[3]});
  }
  const json& humans = r.list(r.member(c, "crowd", "humans"), "crowd.humans");
  for (std::size_t h = 0; h < humans.size(); ++h) {
    const std::string key = "crowd.humans[" + std::to_string(h) + "]";
    ep.human_radii.push_back(r.nonNegative(r.member(humans[h], key, "radius"), key + ".radius"));
  }
  const json& poses = r.list(r.member(c, "crowd", "robot_poses"), "crowd.robot_poses");
  if (poses.empty()) r.fail("crowd.robot_poses", "expected at least the start pose");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto p = r.numbers(poses[i], "crowd.robot_poses[" + std::to_string(i) + "]", 3);
    ep.robot_poses.emplace_back(p[0], p[1], p[2]);
  }
  const json& rows = r.list(r.member(c, "crowd", "human_positions"), "crowd.human_positions");
  if (rows.size() != poses.size())
    r.fail("crowd.human_positions", "expected " + std::to_string(poses.size()) +
                                        " rows (one per robot pose), got " +
                                        std::to_string(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto row =
        r.numbers(rows[i], "crowd.human_positions[" + std::to_string(i) + "]", 2 * ep.humans());
    for (std::size_t h = 0; h < ep.humans(); ++h)
      ep.human_positions.emplace_back(row[2 * h], row[2 * h + 1]);
  }
  if (c.contains("human_respawns")) {
    const json& respawns = r.list(c["human_respawns"], "crowd.human_respawns");
    for (std::size_t j = 0; j < respawns.size(); ++j) {
      const std::string key = "crowd.human_respawns[" + std::to_string(j) + "]";
      const auto v = r.numbers(respawns[j], key, 4);
      const json& e = respawns[j];
      if (!e[0].is_number_integer() || !e[1].is_number_integer() || v[0] < 1 ||
          v[0] > static_cast<double>(ep.steps()) || v[1] < 0 ||
          v[1] >= static_cast<double>(ep.humans()))
        r.fail(key, "expected [row, human, x, y] with a row in [1, " + std::to_string(ep.steps()) +
                        "] and a human below " + std::to_string(ep.humans()));
      const CrowdEpisode::Respawn respawn{static_cast<std::size_t>(v[0]),
                                          static_cast<std::size_t>(v[1]),
                                          Eigen::Vector2d(v[2], v[3])};
      if (!ep.respawns.empty() &&
          (respawn.row < ep.respawns.back().row ||
           (respawn.row == ep.respawns.back().row && respawn.human <= ep.respawns.back().human)))
        r.fail(key, "expected entries in ascending (row, human) order, each once");
      ep.respawns.push_back(respawn);
    }
  }
  const json& collision = r.member(c, "crowd", "collision");
  if (!collision.is_null()) {
    const json& with = r.member(collision, "crowd.collision", "with");
    const json& index = r.member(collision, "crowd.collision", "index");
    if (!with.is_string() || (with != "human" && with != "wall"))
      r.fail("crowd.collision.with", "expected \"human\" or \"wall\", got " + with.dump());
    const std::size_t count = with == "human" ? ep.humans() : ep.walls.size();
    if (!index.is_number_integer() || index.get<long long>() < 0 ||
        index.get<long long>() >= static_cast<long long>(count))
      r.fail("crowd.collision.index",
             "expected an index below " + std::to_string(count) + ", got " + index.dump());
    ep.collision_with = with.get<std::string>();
    ep.collision_index = index.get<int>();
  }
  return ep;
}

}  // namespace

CrowdEpisode readCrowdEpisode(const std::string& path, long index) {
  runtime::DumpLineReader reader(path);
  std::string line;
  while (reader.next(line)) {
    if (static_cast<long>(reader.lineNumber()) - 1 == index)
      return parseEpisode(line, path + ":" + std::to_string(reader.lineNumber()));
  }
  const std::size_t lines = reader.lineNumber();
  throw ConfigError("--episode " + std::to_string(index) + ": " + path +
                    (lines == 0 ? std::string(" has no episodes")
                                : " has " + std::to_string(lines) + " episode lines (0 to " +
                                      std::to_string(lines - 1) + ")"));
}

}  // namespace qplan::app
