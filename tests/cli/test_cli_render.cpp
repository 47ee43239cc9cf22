// `qplan render` through the qplan binary, on hand-built crowd dumps
// (docs/crowd.md, "Episode dumps, the verifier and pictures"): the PNG
// (decoded with libpng: size from the documented layout, the robot, a human,
// a wall and the background where the layout puts them), the GIF (decoded
// with giflib: GIF89a, a looping animation, one frame per pose, the delays,
// and its last frame, drawn frame over frame, equal to the PNG), and bad
// input: the documented exit codes and messages, with the output untouched.
#include <gif_lib.h>

#include <cmath>

#include "cli_support.hpp"
#include "png_decode.hpp"

namespace {

using namespace qplan_cli_test;
using nlohmann::json;
using qplan_test::decodePng;
using qplan_test::Image;

/// Robot radius 0.5 up x = 0 from (0, 0) to the goal (0, 2) in 4 steps of
/// 0.25 s; human 0 (radius 0.5) stands at (2, 1), human 1 walks down x = -2
/// from y = 2 to 0; a wall [3, -1, 4, 3]. World box with the 0.5 m margin:
/// x in [-3, 4.5], y in [-1.5, 3.5], 7.5 x 5 m; at 48 px/m 360 x 240 pixels
/// under a header of 11 rows (text size 1 below 480 pixels), wide enough for
/// the longest last header of the tests, "t = 0.50 s  step 2/2  seed 8
/// collision with human 0" (6 x 53 pixels).
json successEpisode() {
  json poses = json::array(), velocities = json::array(), humans = json::array();
  for (int k = 0; k <= 4; ++k) {
    poses.push_back({0.0, 0.5 * k, std::acos(0.0)});
    humans.push_back({2.0, 1.0, -2.0, 2.0 - 0.5 * k});
    if (k < 4) velocities.push_back({0.0, 2.0});
  }
  return {
      {"seed", 7},
      {"outcome", "success"},
      {"path_length", 2.0},
      {"metrics", {{"navigation_time", 1.0}, {"path_length", 2.0}}},
      {"crowd",
       {{"scenario", "circle_crossing"},
        {"dt", 0.25},
        {"time_limit", 25.0},
        {"discomfort_distance", 0.2},
        {"robot",
         {{"radius", 0.5},
          {"preferred_speed", 2.0},
          {"kinematics", "holonomic"},
          {"goal", {0.0, 2.0}},
          {"goal_tolerance", 0.25}}},
        {"walls", {{3.0, -1.0, 4.0, 3.0}}},
        {"humans", {{{"radius", 0.5}, {"model", "orca"}}, {{"radius", 0.5}, {"model", "linear"}}}},
        {"robot_poses", poses},
        {"robot_velocities", velocities},
        {"human_positions", humans},
        {"collision", nullptr}}}};
}

/// The same world, cut after 2 steps and said to end in a collision with
/// human 0 (render draws what the dump says; the verifier judges it).
json collisionEpisode() {
  json e = successEpisode();
  e["seed"] = 8;
  e["outcome"] = "collision";
  auto& c = e["crowd"];
  for (const char* key : {"robot_poses", "human_positions", "robot_velocities"})
    while (c[key].size() > (std::string(key) == "robot_velocities" ? 2u : 3u))
      c[key].erase(c[key].size() - 1);
  c["collision"] = {{"with", "human"}, {"index", 0}};
  return e;
}

/// A dump of `lines` (JSON values or raw text), one per line.
std::string writeDump(const TempDir& tmp, const std::string& name, const std::vector<json>& lines) {
  std::string text;
  for (const json& line : lines)
    text += (line.is_string() ? line.get<std::string>() : line.dump()) + "\n";
  const std::string path = tmp.file(name);
  writeFile(path, text);
  return path;
}

constexpr double kScale = 48.0;
constexpr int kWidth = 360, kBand = 11, kHeight = 240 + kBand;

/// Pixel of world point (x, y) in the layout above.
std::pair<int, int> pixelOf(double x, double y) {
  return {static_cast<int>((x + 3.0) * kScale), kBand + static_cast<int>((3.5 - y) * kScale)};
}

std::array<int, 3> at(const Image& image, double x, double y) {
  const auto [px, py] = pixelOf(x, y);
  return image.at(px, py);
}

struct Gif {
  int width = 0, height = 0;
  bool loops = false;
  std::vector<int> delays;      ///< centiseconds, per frame
  std::vector<Image> composed;  ///< each frame drawn over the previous ones
};

/// Decodes a GIF with giflib (DGifSlurp) and composes its frames; fails the
/// test if it is not one.
Gif decodeGif(const std::string& path) {
  Gif out;
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (!gif) {
    ADD_FAILURE() << path << ": not a GIF: " << GifErrorString(error);
    return out;
  }
  if (DGifSlurp(gif) != GIF_OK) {
    ADD_FAILURE() << path << ": GIF does not decode: " << GifErrorString(gif->Error);
    DGifCloseFile(gif, &error);
    return out;
  }
  out.width = gif->SWidth;
  out.height = gif->SHeight;
  Image canvas{out.width, out.height, std::vector<unsigned char>(3u * out.width * out.height, 0)};
  for (int i = 0; i < gif->ImageCount; ++i) {
    const SavedImage& frame = gif->SavedImages[i];
    for (int b = 0; b + 1 < frame.ExtensionBlockCount; ++b) {
      const ExtensionBlock& e = frame.ExtensionBlocks[b];
      if (e.Function == APPLICATION_EXT_FUNC_CODE && e.ByteCount == 11 &&
          std::string(reinterpret_cast<const char*>(e.Bytes), 11) == "NETSCAPE2.0")
        out.loops = true;
    }
    GraphicsControlBlock control{};
    DGifSavedExtensionToGCB(gif, i, &control);
    out.delays.push_back(control.DelayTime);
    const GifImageDesc& d = frame.ImageDesc;
    const ColorMapObject* map = d.ColorMap ? d.ColorMap : gif->SColorMap;
    for (int y = 0; y < d.Height; ++y)
      for (int x = 0; x < d.Width; ++x) {
        const GifColorType c = map->Colors[frame.RasterBits[y * d.Width + x]];
        const std::size_t p = 3u * ((d.Top + y) * static_cast<std::size_t>(out.width) + d.Left + x);
        canvas.rgb[p] = c.Red;
        canvas.rgb[p + 1] = c.Green;
        canvas.rgb[p + 2] = c.Blue;
      }
    out.composed.push_back(canvas);
  }
  DGifCloseFile(gif, &error);
  return out;
}

const std::array<int, 3> kRobot{40, 100, 230}, kHuman0{230, 120, 20}, kHuman1{40, 160, 70},
    kWall{150, 150, 150}, kWhite{255, 255, 255}, kBandGrey{238, 238, 238}, kRed{255, 0, 0},
    kGoalZone{255, 214, 214};

TEST(CliRender, PngIsTheLastFrameWithEverythingWhereTheLayoutPutsIt) {
  const TempDir tmp("qplan_render_png");
  const std::string dump = writeDump(tmp, "dump.jsonl", {collisionEpisode(), successEpisode()});
  const std::string out = tmp.file("episode.png");
  const RunResult r = runQplan({"render", dump, "--episode", "1", "--out", out, "--scale", "48"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.out, "render: " + dump + ":2 (seed 7, success, 4 steps) -> " + out +
                       ": 360 x 251 pixels, 1 frame\n");
  EXPECT_EQ(readFile(out).substr(0, 8), "\x89PNG\r\n\x1a\n");
  const Image png = decodePng(out);
  ASSERT_EQ(png.width, kWidth);
  ASSERT_EQ(png.height, kHeight);
  EXPECT_EQ(at(png, 0.0, 1.8), kRobot);  // below the centre of the last pose (0, 2)
  EXPECT_EQ(at(png, 0.0, 0.75), (std::array<int, 3>{130, 170, 245}));  // its trail
  EXPECT_EQ(at(png, 2.3, 1.0), kHuman0);
  EXPECT_EQ(at(png, -2.3, 0.0), kHuman1);  // human 1's last position (-2, 0)
  EXPECT_EQ(at(png, 3.5, 0.0), kWall);
  EXPECT_EQ(at(png, -2.9, -1.4), kWhite);
  EXPECT_EQ(png.at(kWidth - 1, 1), kBandGrey);
  // Deterministic: the same bytes again.
  const std::string again = tmp.file("again.png");
  ASSERT_EQ(runQplan({"render", dump, "--episode", "1", "--out", again, "--scale", "48"}).exit_code,
            0);
  EXPECT_EQ(readFile(out), readFile(again));
}

TEST(CliRender, AReplacedHumansTrailEndsWhereItWasReplaced) {
  // Human 1 is replaced after step 2: it ended that step at (-2, 1), and its
  // replacement stands at (-1.5, 2.5) from row 2 on (inside the same world
  // box). Its trail runs (-2, 2) -> (-2, 1.5) -> (-2, 1), never on to the
  // replacement.
  json respawn = successEpisode();
  auto& rows = respawn["crowd"]["human_positions"];
  for (std::size_t k = 2; k < rows.size(); ++k) {
    rows[k][2] = -1.5;
    rows[k][3] = 2.5;
  }
  respawn["crowd"]["human_respawns"] = json::array({json::array({2, 1, -2.0, 1.0})});
  json unrecorded = respawn;
  unrecorded["crowd"].erase("human_respawns");
  const TempDir tmp("qplan_render_respawn");
  const std::string dump = writeDump(tmp, "dump.jsonl", {respawn, unrecorded});
  for (int episode : {0, 1}) {
    const std::string out = tmp.file("e" + std::to_string(episode) + ".png");
    const RunResult r = runQplan(
        {"render", dump, "--episode", std::to_string(episode), "--out", out, "--scale", "48"});
    ASSERT_EQ(r.exit_code, 0) << describe(r);
    const Image png = decodePng(out);
    EXPECT_EQ(at(png, -1.8, 2.5), kHuman1);  // the replacement
    // A third of the way from (-2, 1.5) to (-1.5, 2.5): on a trail only when
    // the dump does not say that the human was replaced.
    if (episode == 0)
      EXPECT_EQ(at(png, -2.0 + 0.5 / 3.0, 1.5 + 1.0 / 3.0), kWhite);
    else
      EXPECT_NE(at(png, -2.0 + 0.5 / 3.0, 1.5 + 1.0 / 3.0), kWhite);
  }
}

TEST(CliRender, GifHasAFramePerPoseAndEndsOnThePicture) {
  const TempDir tmp("qplan_render_gif");
  const std::string dump = writeDump(tmp, "dump.jsonl", {successEpisode(), collisionEpisode()});
  for (const std::string episode : {"0", "1"}) {
    SCOPED_TRACE("episode " + episode);
    const std::string gif_path = tmp.file("e" + episode + ".gif");
    const std::string png_path = tmp.file("e" + episode + ".png");
    const RunResult r =
        runQplan({"render", dump, "--episode", episode, "--out", gif_path, "--scale", "48"});
    ASSERT_EQ(r.exit_code, 0) << describe(r);
    ASSERT_EQ(runQplan({"render", dump, "--episode", episode, "--out", png_path, "--scale", "48"})
                  .exit_code,
              0);
    const std::size_t frames = episode == "0" ? 5 : 3;
    EXPECT_CONTAINS(r.out, "360 x 251 pixels, " + std::to_string(frames) + " frames");
    EXPECT_EQ(readFile(gif_path).substr(0, 6), "GIF89a");
    const Gif gif = decodeGif(gif_path);
    EXPECT_EQ(gif.width, kWidth);
    EXPECT_EQ(gif.height, kHeight);
    EXPECT_TRUE(gif.loops);
    ASSERT_EQ(gif.composed.size(), frames);
    // Real time at dt 0.25 s: 25 cs a frame; the last one held 2 s.
    std::vector<int> delays(frames, 25);
    delays.back() = 200;
    EXPECT_EQ(gif.delays, delays);
    EXPECT_EQ(at(gif.composed[0], 0.0, -0.2), kRobot);    // the start pose (0, 0)
    EXPECT_EQ(at(gif.composed[0], 0.0, 1.8), kGoalZone);  // no robot there yet
    EXPECT_EQ(at(gif.composed[0], -2.3, 2.0), kHuman1);
    const Image png = decodePng(png_path);
    EXPECT_TRUE(gif.composed.back().rgb == png.rgb) << "the last frame differs from the PNG";
  }
  // The collision: a red ring around the robot (radius 0.5, at (0, 1)) and human 0.
  const Image hit = decodePng(tmp.file("e1.png"));
  EXPECT_EQ(at(hit, 0.0, 1.0 - 0.5 - 1.5 / kScale), kRed);
  EXPECT_EQ(at(hit, 2.0, 1.0 + 0.5 + 1.5 / kScale), kRed);
  // --fps sets the delay.
  const std::string fast = tmp.file("fast.gif");
  ASSERT_EQ(runQplan({"render", dump, "--episode", "0", "--out", fast, "--fps", "10"}).exit_code,
            0);
  EXPECT_EQ(decodeGif(fast).delays, (std::vector<int>{10, 10, 10, 10, 200}));
}

TEST(CliRender, ReadsGzipDumps) {
  const TempDir tmp("qplan_render_gz");
  const std::string plain = writeDump(tmp, "dump.jsonl", {successEpisode()});
  const std::string gz = tmp.file("dump.jsonl.gz");
  ASSERT_EQ(std::system(("gzip -c " + shellQuote(plain) + " > " + shellQuote(gz)).c_str()), 0);
  const RunResult r = runQplan({"render", gz, "--episode", "0", "--out", tmp.file("a.png")});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, gz + ":1 (seed 7, success, 4 steps)");
}

struct BadCase {
  std::string name;
  std::vector<std::string> args;  ///< after "render"; DUMP, OUT replaced
  int exit_code;
  std::string message;  ///< on stderr
};

TEST(CliRender, BadInputFailsWithTheDocumentedCodeAndWritesNothing) {
  const TempDir tmp("qplan_render_bad");
  json short_row = successEpisode();
  short_row["crowd"]["human_positions"][2].erase(3);
  json no_goal = successEpisode();
  no_goal["crowd"]["robot"].erase("goal");
  json negative_radius = successEpisode();
  negative_radius["crowd"]["robot"]["radius"] = -1.0;
  json bad_respawn = successEpisode();
  bad_respawn["crowd"]["human_respawns"] = json::array({json::array({0, 0, 1.0, 1.0})});
  const json grid_episode = {{"seed", 1}, {"outcome", "success"}, {"map", {"..."}}};
  const std::string dump =
      writeDump(tmp, "dump.jsonl",
                {successEpisode(), json("{\"seed\": 2, \"outcome\":"), grid_episode, short_row,
                 no_goal, negative_radius, bad_respawn});
  const std::string garbage_gz = tmp.file("garbage.jsonl.gz");
  writeFile(garbage_gz, std::string("\x1f\x8b\x08\x00garbage", 11));
  const std::string missing = tmp.file("missing.jsonl");
  const std::vector<BadCase> cases = {
      {"missing dump", {missing, "--episode", "0"}, 4, missing + ": not found"},
      {"corrupt gzip", {garbage_gz, "--episode", "0"}, 4, garbage_gz},
      {"episode past the end",
       {dump, "--episode", "7"},
       2,
       "--episode 7: " + dump + " has 7 episode lines (0 to 6)"},
      {"not JSON", {dump, "--episode", "1"}, 4, dump + ":2: not JSON"},
      {"no crowd record", {dump, "--episode", "2"}, 4, dump + ":3: no \"crowd\" record"},
      {"short row",
       {dump, "--episode", "3"},
       4,
       dump + ":4: crowd.human_positions[2]: expected a list of 4 numbers"},
      {"missing key", {dump, "--episode", "4"}, 4, dump + ":5: crowd.robot.goal: missing key"},
      {"negative radius",
       {dump, "--episode", "5"},
       4,
       dump + ":6: crowd.robot.radius: expected a number >= 0"},
      {"respawn in row 0",
       {dump, "--episode", "6"},
       4,
       dump + ":7: crowd.human_respawns[0]: expected [row, human, x, y] with a row in [1, 4]"},
      {"scale too large for the world",
       {dump, "--episode", "0", "--scale", "1000"},
       2,
       "--scale 1000: the picture of " + dump + ":1"},
      {"scale zero", {dump, "--episode", "0", "--scale", "0"}, 64, "--scale"},
      {"scale nan", {dump, "--episode", "0", "--scale", "nan"}, 64, "--scale"},
      {"scale negative", {dump, "--episode", "0", "--scale", "-3"}, 64, "--scale"},
      {"scale word", {dump, "--episode", "0", "--scale", "big"}, 64, "--scale"},
      {"negative episode", {dump, "--episode", "-1"}, 64, "--episode"},
      {"fps zero", {dump, "--episode", "0", "--fps", "0"}, 64, "--fps"},
      {"no episode", {dump}, 64, "--episode is required"},
  };
  const std::string out = tmp.file("out.png");
  const std::string before = "an earlier picture";
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    writeFile(out, before);
    std::vector<std::string> args{"render"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", out});
    const RunResult r = runQplan(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << describe(r);
    EXPECT_CONTAINS(r.err, c.message);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(readFile(out), before);
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  // An output name that is neither .png nor .gif is a usage error; nothing is created.
  const std::string jpg = tmp.file("out.jpg");
  const RunResult r = runQplan({"render", dump, "--episode", "0", "--out", jpg});
  EXPECT_EQ(r.exit_code, 64) << describe(r);
  EXPECT_CONTAINS(r.err, "expected a file name ending in .png or .gif");
  EXPECT_FALSE(fs::exists(jpg));
}

}  // namespace
