// qplan::ClippedReadings: readings outside their declared bounds are counted
// per feature with the first one kept (docs/reliability.md, "Readings outside
// their bounds"); the runtime's warnings over it: tests/runtime/test_clip_watch.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_counter.hpp"
#include "qplan/clipped_readings.hpp"

namespace {

using qplan::BoxSpace;
using qplan::ClippedReadings;
using qplan::Pose2D;

BoxSpace box() {
  BoxSpace b;
  b.low = Eigen::Vector3d(0.0, -1.0, 0.0);
  b.high = Eigen::Vector3d(1.0, 1.0, 30.0);
  b.names = {"a", "b", "goal_distance"};
  return b;
}

TEST(ClippedReadings, CountsEachSideOfEachBoundAndKeepsTheFirst) {
  const BoxSpace b = box();
  ClippedReadings c;
  c.reset(b.dim());
  c.record(Eigen::Vector3d(0.5, 0.0, 30.0), b, {1, 2, 0});  // on the bounds: not clipped
  EXPECT_EQ(c.total(), 0);
  c.record(Eigen::Vector3d(-0.25, 0.0, 41.5), b, {3.5, 4.5, 0.5});
  c.record(Eigen::Vector3d(2.0, 0.0, 35.0), b, {5.5, 6.5, 1.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.record(Eigen::Vector3d(nan, nan, nan), b, {7, 7, 0});  // NaN: no bound applies
  EXPECT_EQ(c.count(0), 2);
  EXPECT_EQ(c.count(1), 0);
  EXPECT_EQ(c.count(2), 2);
  EXPECT_EQ(c.total(), 4);
  EXPECT_EQ(c.first(0).value, -0.25);
  EXPECT_EQ(c.first(0).bound, 0.0);  // below: the low bound
  EXPECT_EQ(c.first(2).value, 41.5);
  EXPECT_EQ(c.first(2).bound, 30.0);  // above: the high bound
  EXPECT_EQ(c.first(2).pose.x, 3.5);
  EXPECT_EQ(c.first(2).pose.y, 4.5);
  c.reset(b.dim());
  EXPECT_EQ(c.total(), 0);
  EXPECT_EQ(c.count(0), 0);
}

TEST(ClippedReadings, RecordNeverAllocates) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const BoxSpace b = box();
  ClippedReadings c;
  c.reset(b.dim());
  const Eigen::Vector3d out_of_bounds(-1.0, 5.0, 99.0);
  std::size_t allocations = 0;
  {
    qplan::test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) c.record(out_of_bounds, b, {0, 0, 0});
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(c.total(), 300);
}

}  // namespace
