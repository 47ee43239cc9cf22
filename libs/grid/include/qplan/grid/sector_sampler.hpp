#pragma once
// The paper's three sectors on the lattice (paper §2, docs/paper-mapping.md §2),
// shared by the sector3 and ego_patch sensors. In the robot frame forward is
// 90°; sectors are left [110°, 160°], front [70°, 110°) and right [20°, 70°).
// A sample point's distance is its Chebyshev distance in steps from the
// robot; a sector reads the nearest occupied sample, or 0 for none.
#include <Eigen/Core>

#include <array>
#include <vector>

#include "qplan/world.hpp"

namespace qplan::grid {

/// Sector index of a bearing (robot frame, degrees, forward = 90°), or -1.
/// 0 = left (λ1), 1 = front (λ2), 2 = right (λ3).
int sectorOfBearing(double bearing_deg);

/// Signed angle from `yaw` to the direction (dx, dy), in (-π, π], left positive.
double relativeBearing(double yaw, double dx, double dy);

struct SectorSample {
  int dx;
  int dy;
  int steps;   // Chebyshev distance
  int sector;  // 0, 1 or 2
};

/// The sample offsets (world-aligned lattice) that fall in a sector for a
/// robot with heading `yaw`, sorted by distance.
std::vector<SectorSample> sectorSamples(double yaw, int range);

/// Sector readings (d1, d2, d3) with the sample lists of the 8 grid headings
/// computed once; other headings are computed per call. Const and re-entrant.
class SectorSampler {
 public:
  explicit SectorSampler(int range = 3);
  int range() const { return range_; }
  /// Readings for a robot at `position` with heading `yaw`, samples `step` apart.
  std::array<int, 3> readings(const WorldQuery& world, const Eigen::Vector2d& position, double yaw,
                              double step) const;

 private:
  int range_;
  std::array<std::vector<SectorSample>, 8> by_heading_;
};

}  // namespace qplan::grid
