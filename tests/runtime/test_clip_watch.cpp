// qplan::runtime::ClipWatch over core's ClippedReadings: a run counts the
// readings outside their declared bounds by feature name and warns once per
// feature (docs/reliability.md, "Readings outside their bounds").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "alloc_counter.hpp"
#include "qplan/clipped_readings.hpp"
#include "qplan/runtime/clip_watch.hpp"

namespace {

using qplan::BoxSpace;
using qplan::ClippedReadings;
using qplan::runtime::ClipCounts;
using qplan::runtime::ClipWatch;

BoxSpace box() {
  BoxSpace b;
  b.low = Eigen::Vector3d(0.0, -1.0, 0.0);
  b.high = Eigen::Vector3d(1.0, 1.0, 30.0);
  b.names = {"a", "b", "goal_distance"};
  return b;
}

std::int64_t countOf(const ClipCounts& counts, const std::string& feature) {
  for (const auto& c : counts)
    if (c.feature == feature) return c.count;
  return 0;
}

TEST(ClipWatch, CountsSinceWatchSumsByNameAndWarnsOncePerFeature) {
  const BoxSpace b = box();
  ClippedReadings train, eval;
  train.reset(b.dim());
  eval.reset(b.dim());
  train.record(Eigen::Vector3d(2.0, 0.0, 0.0), b, {0, 0, 0});  // before watch(): not the run's
  ClipWatch watch;
  watch.watch(train, b, "training");
  watch.watch(eval, b, "evaluation");
  EXPECT_TRUE(watch.counts().empty());
  testing::internal::CaptureStderr();
  train.record(Eigen::Vector3d(2.0, 0.0, 31.0), b, {1.5, 2.5, 0.0});
  eval.record(Eigen::Vector3d(0.5, 0.0, 40.0), b, {3.5, 4.5, 0.0});
  watch.poll();
  train.record(Eigen::Vector3d(3.0, 0.0, 32.0), b, {1.5, 2.5, 0.0});
  watch.poll();
  const std::string err = testing::internal::GetCapturedStderr();
  // One line for 'a' and one for 'goal_distance', although both were clipped
  // again and in both sources.
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;
  // The first reading the source counted (here one from before watch()).
  EXPECT_NE(err.find("training: feature 0 'a' read 2, above its declared bound 1, at pose (0, 0, "
                     "yaw 0)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("feature 2 'goal_distance' read 31, above its declared bound 30"),
            std::string::npos)
      << err;
  const ClipCounts counts = watch.counts();
  EXPECT_EQ(countOf(counts, "a"), 2);
  EXPECT_EQ(countOf(counts, "goal_distance"), 3);
  EXPECT_EQ(countOf(counts, "b"), 0);
  EXPECT_EQ(counts.size(), 2u);
}

TEST(ClipWatch, RestoredCountsAddUpAndAreNotWarnedAgain) {
  const BoxSpace b = box();
  ClippedReadings c;
  c.reset(b.dim());
  ClipWatch watch;
  watch.watch(c, b, "");
  watch.restore({{"goal_distance", 7}});
  testing::internal::CaptureStderr();
  c.record(Eigen::Vector3d(0.0, -2.0, 33.0), b, {0, 0, 0});
  watch.poll();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("goal_distance"), std::string::npos) << err;  // warned before the resume
  EXPECT_NE(err.find("feature 1 'b' read -2, below its declared bound -1"), std::string::npos)
      << err;
  EXPECT_EQ(countOf(watch.counts(), "goal_distance"), 8);
  EXPECT_EQ(countOf(watch.counts(), "b"), 1);
}

TEST(ClipWatch, PollWithoutNewClippingDoesNotAllocate) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const BoxSpace b = box();
  ClippedReadings c;
  c.reset(b.dim());
  ClipWatch watch(false);
  watch.watch(c, b, "");
  c.record(Eigen::Vector3d(5.0, 0.0, 0.0), b, {0, 0, 0});
  watch.poll();  // the first time: remembers the feature
  const Eigen::Vector3d reading(5.0, 0.0, 0.0);
  std::size_t allocations = 0;
  {
    qplan::test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) {
      c.record(reading, b, {0, 0, 0});
      watch.poll();
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(ClipWatch, CountsRoundTripThroughJson) {
  const ClipCounts counts{{"goal_distance", 12}, {"heading_cos", 3}};
  const ClipCounts back = qplan::runtime::clipCountsFromJson(qplan::runtime::toJson(counts));
  EXPECT_EQ(countOf(back, "goal_distance"), 12);
  EXPECT_EQ(countOf(back, "heading_cos"), 3);
  EXPECT_EQ(back.size(), 2u);
  EXPECT_EQ(qplan::runtime::toJson({}), "{}");
  EXPECT_THROW(qplan::runtime::clipCountsFromJson("{\"a\": -1}"), std::invalid_argument);
  EXPECT_THROW(qplan::runtime::clipCountsFromJson("{\"a\": 1.5}"), std::invalid_argument);
  EXPECT_THROW(qplan::runtime::clipCountsFromJson("[1]"), std::invalid_argument);
}

}  // namespace
