#include "qplan/grid/sector_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "qplan/grid/motion.hpp"

namespace qplan::grid {

int sectorOfBearing(double bearing_deg) {
  if (bearing_deg >= 110.0 && bearing_deg <= 160.0) return 0;
  if (bearing_deg >= 70.0 && bearing_deg < 110.0) return 1;
  if (bearing_deg >= 20.0 && bearing_deg < 70.0) return 2;
  return -1;
}

double relativeBearing(double yaw, double dx, double dy) {
  double a = std::atan2(dy, dx) - yaw;
  a = std::remainder(a, 2.0 * M_PI);  // [-π, π]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

std::vector<SectorSample> sectorSamples(double yaw, int range) {
  std::vector<SectorSample> samples;
  for (int dy = -range; dy <= range; ++dy)
    for (int dx = -range; dx <= range; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double bearing = 90.0 + relativeBearing(yaw, dx, dy) * 180.0 / M_PI;
      const int sector = sectorOfBearing(bearing);
      if (sector >= 0) samples.push_back({dx, dy, std::max(std::abs(dx), std::abs(dy)), sector});
    }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const SectorSample& a, const SectorSample& b) { return a.steps < b.steps; });
  return samples;
}

namespace {
std::array<int, 3> readingsFrom(const std::vector<SectorSample>& samples, const WorldQuery& world,
                                const Eigen::Vector2d& position, double step) {
  std::array<int, 3> d{0, 0, 0};
  for (const auto& s : samples) {
    if (d[s.sector] != 0) continue;  // samples are sorted: first hit is nearest
    if (world.occupiedAt(position + step * Eigen::Vector2d(s.dx, s.dy))) d[s.sector] = s.steps;
  }
  return d;
}
}  // namespace

SectorSampler::SectorSampler(int range) : range_(range) {
  for (int h = 0; h < 8; ++h) by_heading_[h] = sectorSamples(headingYaw(h), range_);
}

std::array<int, 3> SectorSampler::readings(const WorldQuery& world, const Eigen::Vector2d& position,
                                           double yaw, double step) const {
  if (const std::optional<int> h = latticeHeading(yaw))
    return readingsFrom(by_heading_[*h], world, position, step);
  return readingsFrom(sectorSamples(yaw, range_), world, position, step);
}

}  // namespace qplan::grid
