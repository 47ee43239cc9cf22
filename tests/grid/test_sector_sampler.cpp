// The paper's three sectors on the lattice (qplan/grid/sector_sampler.hpp,
// docs/paper-mapping.md §2): the bearing-to-sector rule, the relative bearing
// and the sample lists. Sectors in the robot frame (forward = 90°): left
// [110°,160°], front [70°,110°), right [20°,70°). The readings themselves are
// tested through the sensors that use them (plugins/sector3/test,
// plugins/ego_patch/test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "qplan/grid/sector_sampler.hpp"
#include "qplan/rng.hpp"

namespace qplan::grid {
namespace {

// ---------------------------------------------------------------------------
// sectorOfBearing, relativeBearing
// ---------------------------------------------------------------------------

TEST(SectorOfBearing, Boundaries) {
  EXPECT_EQ(sectorOfBearing(160.0), 0);
  EXPECT_EQ(sectorOfBearing(135.0), 0);
  EXPECT_EQ(sectorOfBearing(110.0), 0);  // 110 belongs to the closed left sector
  EXPECT_EQ(sectorOfBearing(160.0001), -1);
  EXPECT_EQ(sectorOfBearing(109.9999), 1);
  EXPECT_EQ(sectorOfBearing(90.0), 1);
  EXPECT_EQ(sectorOfBearing(70.0), 1);
  EXPECT_EQ(sectorOfBearing(69.9999), 2);
  EXPECT_EQ(sectorOfBearing(45.0), 2);
  EXPECT_EQ(sectorOfBearing(20.0), 2);
  EXPECT_EQ(sectorOfBearing(19.9999), -1);
  EXPECT_EQ(sectorOfBearing(0.0), -1);
  EXPECT_EQ(sectorOfBearing(180.0), -1);  // directly left
  EXPECT_EQ(sectorOfBearing(-90.0), -1);  // behind
  EXPECT_EQ(sectorOfBearing(270.0), -1);  // behind
}

TEST(RelativeBearing, SignIsLeftPositive) {
  // Facing +x: +y is on the left.
  EXPECT_NEAR(relativeBearing(0.0, 0.0, 1.0), M_PI / 2, 1e-12);
  EXPECT_NEAR(relativeBearing(0.0, 0.0, -1.0), -M_PI / 2, 1e-12);
  EXPECT_NEAR(relativeBearing(0.0, 1.0, 1.0), M_PI / 4, 1e-12);
  // Facing +y (north): west is on the left, east on the right.
  EXPECT_NEAR(relativeBearing(M_PI / 2, -1.0, 0.0), M_PI / 2, 1e-12);
  EXPECT_NEAR(relativeBearing(M_PI / 2, 1.0, 0.0), -M_PI / 2, 1e-12);
  // Facing 315° (south-east): +x is 45° to the left; yaw −45° is the same heading.
  EXPECT_NEAR(relativeBearing(7 * M_PI / 4, 1.0, 0.0), M_PI / 4, 1e-12);
  EXPECT_NEAR(relativeBearing(-M_PI / 4, 1.0, 0.0), M_PI / 4, 1e-12);
}

TEST(RelativeBearing, BehindIsPlusPiNotMinusPi) {
  // The range is (−π, π]: straight behind is +π.
  EXPECT_DOUBLE_EQ(relativeBearing(0.0, -1.0, 0.0), M_PI);
  EXPECT_DOUBLE_EQ(relativeBearing(M_PI, 1.0, 0.0), M_PI);  // atan2 − yaw = −π exactly
  EXPECT_NEAR(relativeBearing(3 * M_PI / 4, 1.0, -1.0), M_PI, 1e-12);
  EXPECT_GT(relativeBearing(3 * M_PI / 4, 1.0, -1.0), 0.0);
}

TEST(RelativeBearing, RangeAndConsistencyOnRandomInputs) {
  Rng rng(5);
  for (int i = 0; i < 5000; ++i) {
    const double yaw = -20.0 + 40.0 * rng.uniform01();
    const double dx = rng.uniform01() - 0.5, dy = rng.uniform01() - 0.5;
    const double b = relativeBearing(yaw, dx, dy);
    EXPECT_GT(b, -M_PI);
    EXPECT_LE(b, M_PI);
    // Rotating the heading by b gives the direction (dx, dy).
    const double n = std::hypot(dx, dy);
    EXPECT_NEAR(std::cos(yaw + b), dx / n, 1e-9);
    EXPECT_NEAR(std::sin(yaw + b), dy / n, 1e-9);
  }
}

TEST(SectorSamples, CountsAndOrder) {
  // Heading 0, range 3 (by hand):
  //  left  (α ∈ [20°,70°]): (1,1) (2,1) (2,2) (1,2) (3,2) (3,3) (2,3)   -> 7
  //  front (α ∈ [−20°,20°)): (1,0) (2,0) (3,0) (3,1) (3,−1)            -> 5
  //  right: the mirror of left                                          -> 7
  // (1,3) is at 71.6° and (0,1) at 90°: in no sector.
  auto count = [](const std::vector<SectorSample>& s, int sector) {
    int n = 0;
    for (const auto& x : s) n += x.sector == sector;
    return n;
  };
  const auto axis = sectorSamples(0.0, 3);
  EXPECT_EQ(axis.size(), 19u);
  EXPECT_EQ(count(axis, 0), 7);
  EXPECT_EQ(count(axis, 1), 5);
  EXPECT_EQ(count(axis, 2), 7);
  // Heading 1 (45°): front α ∈ [25°,65°): (1,1) (2,1) (1,2) (2,2) (3,2) (2,3) (3,3) -> 7;
  // left α ∈ [65°,115°]: (0,1) (0,2) (0,3) (1,3) (−1,3) -> 5; right: mirror -> 5.
  const auto diag = sectorSamples(M_PI / 4, 3);
  EXPECT_EQ(diag.size(), 17u);
  EXPECT_EQ(count(diag, 0), 5);
  EXPECT_EQ(count(diag, 1), 7);
  EXPECT_EQ(count(diag, 2), 5);
  for (const auto* s : {&axis, &diag})
    for (std::size_t i = 0; i < s->size(); ++i) {
      const auto& x = (*s)[i];
      EXPECT_EQ(x.steps, std::max(std::abs(x.dx), std::abs(x.dy)));
      if (i > 0) {
        EXPECT_LE((*s)[i - 1].steps, x.steps) << "not sorted by distance";
      }
    }
}

}  // namespace
}  // namespace qplan::grid
