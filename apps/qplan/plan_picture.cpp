#include "plan_picture.hpp"

#include <png.h>

#include <csetjmp>

#include <algorithm>
#include <array>
#include <cmath>

#include "qplan/errors.hpp"

namespace qplan::app {

namespace {

using Rgb = std::array<unsigned char, 3>;
constexpr Rgb kFree{255, 255, 255};
constexpr Rgb kOccupied{64, 64, 64};
constexpr Rgb kNewObstacle{255, 140, 0};  // cells the planner did not know
constexpr Rgb kPath{30, 90, 220};
constexpr Rgb kStart{20, 170, 60};
constexpr Rgb kGoal{220, 40, 40};

class Canvas {
 public:
  Canvas(int width, int height) : width_(width), height_(height), rgb_(3u * width * height) {}
  void set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    std::copy(c.begin(), c.end(), rgb_.begin() + 3 * (static_cast<std::size_t>(y) * width_ + x));
  }
  /// Every pixel whose centre lies within `half_width` of segment a-b.
  void segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width,
               const Rgb& c) {
    const int x0 = static_cast<int>(std::floor(std::min(a.x(), b.x()) - half_width));
    const int x1 = static_cast<int>(std::ceil(std::max(a.x(), b.x()) + half_width));
    const int y0 = static_cast<int>(std::floor(std::min(a.y(), b.y()) - half_width));
    const int y1 = static_cast<int>(std::ceil(std::max(a.y(), b.y()) + half_width));
    const Eigen::Vector2d d = b - a;
    const double len2 = d.squaredNorm();
    for (int y = std::max(y0, 0); y <= std::min(y1, height_ - 1); ++y)
      for (int x = std::max(x0, 0); x <= std::min(x1, width_ - 1); ++x) {
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
        if ((p - (a + t * d)).norm() <= half_width) set(x, y, c);
      }
  }
  void disc(const Eigen::Vector2d& centre, double radius, const Rgb& c) {
    segment(centre, centre, radius, c);
  }
  const std::vector<unsigned char>& rgb() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<unsigned char> rgb_;
};

/// What libpng writes into, and the message of its last error.
struct PngSink {
  std::string bytes;
  std::string error;
};

void appendToSink(png_structp png, png_bytep data, png_size_t length) {
  static_cast<PngSink*>(png_get_io_ptr(png))
      ->bytes.append(reinterpret_cast<const char*>(data), length);
}

// libpng's error handler must not return: it records the message and jumps
// back to encodePng's setjmp (no C++ exception crosses libpng's C frames).
void pngError(png_structp png, png_const_charp message) {
  static_cast<PngSink*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

std::string encodePng(const std::vector<unsigned char>& rgb, int width, int height) {
  PngSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, pngError, pngWarning);
  if (!png) throw Error("cannot encode the plan picture: png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("cannot encode the plan picture: png_create_info_struct failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("cannot encode the plan picture: libpng: " + sink.error);
  }
  png_set_write_fn(png, &sink, appendToSink, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + 3u * static_cast<std::size_t>(y) *
                                                              static_cast<std::size_t>(width)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(sink.bytes);
}

}  // namespace

int planPictureScale(const GridMap& map) {
  const int side = std::max({map.width(), map.height(), 1});
  return std::clamp(800 / side, 1, 16);
}

PlanPicture renderPlanPicture(const GridMap& map, const std::vector<Eigen::Vector2d>& path,
                              const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                              const std::vector<GridCell>& new_obstacles) {
  const int s = planPictureScale(map);
  PlanPicture out;
  out.width = map.width() * s;
  out.height = map.height() * s;
  Canvas canvas(out.width, out.height);
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      const Rgb& c = map.occupied(x, y) ? kOccupied : kFree;
      const int row0 = (map.height() - 1 - y) * s;
      for (int py = row0; py < row0 + s; ++py)
        for (int px = x * s; px < (x + 1) * s; ++px) canvas.set(px, py, c);
    }
  for (const GridCell& cell : new_obstacles) {
    if (!map.inBounds(cell.x, cell.y)) continue;
    const int row0 = (map.height() - 1 - cell.y) * s;
    for (int py = row0; py < row0 + s; ++py)
      for (int px = cell.x * s; px < (cell.x + 1) * s; ++px) canvas.set(px, py, kNewObstacle);
  }
  // World (map units) to pixel coordinates: x right, image rows downward.
  const auto toPixel = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d cells = (p - map.origin()) / map.resolution();
    return Eigen::Vector2d(cells.x() * s, (map.height() - cells.y()) * s);
  };
  const double line = std::max(1.0, s / 5.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    canvas.segment(toPixel(path[i - 1]), toPixel(path[i]), line, kPath);
  const double marker = std::max(3.0, 0.45 * s);
  canvas.disc(toPixel(start), marker, kStart);
  canvas.disc(toPixel(goal), marker, kGoal);
  out.png = encodePng(canvas.rgb(), out.width, out.height);
  return out;
}

}  // namespace qplan::app
