#include "crowd_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "bitmap_font.hpp"
#include "qplan/errors.hpp"

namespace qplan::app {

namespace {

constexpr Rgb kBackground{255, 255, 255};
constexpr Rgb kBand{238, 238, 238};
constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kWall{150, 150, 150};
constexpr Rgb kGoalZone{255, 214, 214};
constexpr Rgb kGoalMark{215, 40, 40};
constexpr Rgb kText{30, 30, 30};
constexpr Rgb kRobot{40, 100, 230};
constexpr Rgb kRobotOutline{15, 40, 110};
constexpr Rgb kRobotTrail{130, 170, 245};
constexpr Rgb kCollision{255, 0, 0};
constexpr Rgb kHumanHues[] = {{230, 120, 20}, {40, 160, 70},  {150, 70, 190}, {200, 50, 120},
                              {20, 150, 160}, {160, 110, 40}, {110, 110, 30}, {220, 170, 0}};
constexpr std::size_t kHues = sizeof kHumanHues / sizeof kHumanHues[0];

Rgb scaled(const Rgb& c, double f) {
  return {static_cast<unsigned char>(c[0] * f), static_cast<unsigned char>(c[1] * f),
          static_cast<unsigned char>(c[2] * f)};
}
Rgb towardWhite(const Rgb& c, double f) {
  const auto mix = [f](unsigned char v) { return static_cast<unsigned char>(v + (255 - v) * f); };
  return {mix(c[0]), mix(c[1]), mix(c[2])};
}
Rgb humanFill(std::size_t h) {
  return kHumanHues[h % kHues];
}
Rgb humanOutline(std::size_t h) {
  return scaled(kHumanHues[h % kHues], 0.6);
}
Rgb humanTrail(std::size_t h) {
  return towardWhite(kHumanHues[h % kHues], 0.55);
}

std::string format(const char* pattern, double v) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}

/// The time-mark period: 0.5, 1, 2, 5, 10, 20, 50 ... s, the smallest with
/// at most 10 marks in `seconds`.
double markPeriod(double seconds) {
  double period = 0.5;
  const double factors[] = {2.0, 2.0, 2.5};
  for (int i = 0; std::floor(seconds / period + 1e-9) > 10.0; ++i) period *= factors[i % 3];
  return period;
}

/// Whether pose row k (>= 1) is the first at or after a multiple of `period`.
bool isMark(std::size_t k, double dt, double period) {
  return std::floor(k * dt / period + 1e-9) > std::floor((k - 1) * dt / period + 1e-9);
}

void drawGrid(RgbImage& image, const CrowdLayout& l) {
  double step = 1.0;
  for (const double s : {5.0, 10.0, 50.0, 100.0, 500.0, 1000.0})
    if (step * l.scale < 20.0) step = s;
  const double x_max = l.x_min + (l.width - 0.0) / l.scale;
  const double y_min = l.y_max - (l.height - l.band) / l.scale;
  for (double x = std::ceil(l.x_min / step) * step; x <= x_max; x += step) {
    const double px = l.toPixel({x, 0.0}).x();
    image.box(px - 0.5, l.band, px + 0.5, l.height, kGrid);
  }
  for (double y = std::ceil(y_min / step) * step; y <= l.y_max; y += step) {
    const double py = l.toPixel({0.0, y}).y();
    image.box(0, py - 0.5, l.width, py + 0.5, kGrid);
  }
}

void drawWall(RgbImage& image, const CrowdLayout& l, const std::array<double, 4>& w, double grow,
              const Rgb& c) {
  const Eigen::Vector2d a = l.toPixel({w[0], w[3]}), b = l.toPixel({w[2], w[1]});
  image.box(a.x() - grow, a.y() - grow, b.x() + grow, b.y() + grow, c);
}

void drawNumber(RgbImage& image, const Eigen::Vector2d& centre, double radius_px, std::size_t n,
                const Rgb& c) {
  const std::string text = std::to_string(n);
  const int width = textAdvance(1) * static_cast<int>(text.size()) - 1;
  if (2.0 * radius_px < width + 3 || 2.0 * radius_px < textHeight(1) + 3) return;
  drawText(image, static_cast<int>(std::lround(centre.x() - width / 2.0)),
           static_cast<int>(std::lround(centre.y() - textHeight(1) / 2.0)), text, 1, c);
}

std::string header(const CrowdEpisode& ep, std::size_t row) {
  std::string text = "t = " + format("%.2f", row * ep.dt) + " s  step " + std::to_string(row) +
                     "/" + std::to_string(ep.steps()) + "  seed " + ep.seed;
  if (row == ep.steps()) {
    text += "  " + ep.outcome;
    if (!ep.collision_with.empty())
      text += " with " + ep.collision_with + " " + std::to_string(ep.collision_index);
  }
  return text;
}

}  // namespace

CrowdLayout crowdLayout(const CrowdEpisode& ep, double scale) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  const auto grow = [&](const Eigen::Vector2d& p, double r) {
    x0 = std::min(x0, p.x() - r);
    y0 = std::min(y0, p.y() - r);
    x1 = std::max(x1, p.x() + r);
    y1 = std::max(y1, p.y() + r);
  };
  for (const auto& p : ep.robot_poses) grow(p.head<2>(), ep.robot_radius);
  for (std::size_t row = 0; row < ep.robot_poses.size(); ++row)
    for (std::size_t h = 0; h < ep.humans(); ++h) grow(ep.humanAt(row, h), ep.human_radii[h]);
  for (const auto& w : ep.walls) {
    grow({w[0], w[1]}, 0.0);
    grow({w[2], w[3]}, 0.0);
  }
  grow(ep.goal, ep.goal_tolerance);
  x0 -= kRenderMargin;
  y0 -= kRenderMargin;
  x1 += kRenderMargin;
  y1 += kRenderMargin;
  CrowdLayout l;
  l.scale = scale > 0.0 ? scale : std::clamp(640.0 / std::max(x1 - x0, y1 - y0), 2.0, 200.0);
  // A narrow world is widened about its centre so that the longest header
  // (the last frame's) fits at text size 1.
  const double header_px = textAdvance(1) * (header(ep, ep.steps()).size() + 1.0);
  const double widen = std::max(0.0, header_px / l.scale - (x1 - x0)) / 2.0;
  x0 -= widen;
  x1 += widen;
  l.x_min = x0;
  l.y_max = y1;
  const double width = std::ceil((x1 - x0) * l.scale);
  const double drawing = std::ceil((y1 - y0) * l.scale);
  const double text_size =
      std::clamp(std::min(std::floor(width / 240.0), std::floor(width / header_px)), 1.0, 3.0);
  const double height = drawing + 11.0 * text_size;
  if (!(width <= kMaxRenderPixels && height <= kMaxRenderPixels))
    throw ConfigError("--scale " + format("%g", l.scale) + ": the picture of " + ep.source +
                      " (a world box of " + format("%g", x1 - x0) + " x " + format("%g", y1 - y0) +
                      " m) would be " + format("%.0f", width) + " x " + format("%.0f", height) +
                      " pixels, over the limit of " + std::to_string(kMaxRenderPixels) +
                      " per side; give a smaller --scale");
  l.width = static_cast<int>(width);
  l.text_size = static_cast<int>(text_size);
  l.band = 11 * l.text_size;
  l.height = static_cast<int>(height);
  return l;
}

std::vector<Rgb> crowdPalette() {
  std::vector<Rgb> palette = {kBackground, kBand,  kGrid,         kWall,       kGoalZone, kGoalMark,
                              kText,       kRobot, kRobotOutline, kRobotTrail, kCollision};
  for (std::size_t h = 0; h < kHues; ++h)
    palette.insert(palette.end(), {humanFill(h), humanOutline(h), humanTrail(h)});
  return palette;
}

RgbImage drawCrowdFrame(const CrowdEpisode& ep, const CrowdLayout& l, std::size_t row) {
  row = std::min(row, ep.steps());
  const bool last = row == ep.steps();
  const double s = l.scale;
  RgbImage image(l.width, l.height, kBackground);
  drawGrid(image, l);
  image.disc(l.toPixel(ep.goal), ep.goal_tolerance * s, kGoalZone);
  image.disc(l.toPixel(ep.goal), std::max(2.0, 0.08 * s), kGoalMark);
  for (std::size_t j = 0; j < ep.walls.size(); ++j) {
    if (last && ep.collision_with == "wall" && static_cast<int>(j) == ep.collision_index)
      drawWall(image, l, ep.walls[j], 3.0, kCollision);
    drawWall(image, l, ep.walls[j], 0.0, kWall);
  }

  // Trails and their time marks.
  const double period = markPeriod(ep.steps() * ep.dt);
  const double dot = std::max(1.5, 0.05 * s);
  for (std::size_t h = 0; h < ep.humans(); ++h)
    for (std::size_t k = 1; k <= row; ++k)
      image.segment(l.toPixel(ep.humanAt(k - 1, h)), l.toPixel(ep.humanEndOfStep(k, h)),
                    std::max(0.75, 0.02 * s), humanTrail(h));
  for (std::size_t k = 1; k <= row; ++k)
    image.segment(l.toPixel(ep.robot_poses[k - 1].head<2>()),
                  l.toPixel(ep.robot_poses[k].head<2>()), std::max(1.0, 0.03 * s), kRobotTrail);
  for (std::size_t k = 1; k <= row; ++k) {
    if (!isMark(k, ep.dt, period)) continue;
    for (std::size_t h = 0; h < ep.humans(); ++h)
      image.disc(l.toPixel(ep.humanAt(k, h)), dot, humanOutline(h));
    const Eigen::Vector2d p = l.toPixel(ep.robot_poses[k].head<2>());
    image.disc(p, dot, kRobotOutline);
    drawText(image, static_cast<int>(p.x() + dot + 2), static_cast<int>(p.y() + dot + 1),
             format("%g", std::round(k * ep.dt * 100.0) / 100.0) + "s", l.text_size, kText);
  }

  // Humans, then the robot, at `row`.
  const double edge = std::max(1.0, 0.03 * s);
  for (std::size_t h = 0; h < ep.humans(); ++h) {
    const Eigen::Vector2d p = l.toPixel(ep.humanAt(row, h));
    const double r = ep.human_radii[h] * s;
    if (last && ep.collision_with == "human" && static_cast<std::size_t>(ep.collision_index) == h)
      image.disc(p, r + 3.0, kCollision);
    image.disc(p, r, humanOutline(h));
    image.disc(p, r - edge, humanFill(h));
    drawNumber(image, p, r - edge, h, kBackground);
  }
  const Eigen::Vector3d& pose = ep.robot_poses[row];
  const Eigen::Vector2d centre = l.toPixel(pose.head<2>());
  const double r = ep.robot_radius * s;
  if (last && !ep.collision_with.empty()) image.disc(centre, r + 3.0, kCollision);
  image.disc(centre, r, kRobotOutline);
  image.disc(centre, r - edge, kRobot);
  const Eigen::Vector2d rim = l.toPixel(
      pose.head<2>() + ep.robot_radius * Eigen::Vector2d(std::cos(pose.z()), std::sin(pose.z())));
  image.segment(centre, rim, std::max(1.0, 0.02 * s), kRobotOutline);

  image.box(0, 0, l.width, l.band, kBand);
  drawText(image, 3 * l.text_size, 2 * l.text_size, header(ep, row), l.text_size, kText);
  return image;
}

}  // namespace qplan::app
