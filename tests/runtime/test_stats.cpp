// qplan/runtime/stats.hpp and qplan/runtime/task_seeds.hpp: the Wilson
// interval every success rate is reported with, and the task seed layout
// that keeps training, evaluation-curve and test tasks disjoint.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>

#include "qplan/runtime/stats.hpp"
#include "qplan/runtime/task_seeds.hpp"

namespace qplan {
namespace {

TEST(Stats, WilsonInterval95) {
  // 95/100 by hand: p = 0.95, z² = 3.8415, denominator 1 + z²/n = 1.038415,
  // centre (0.95 + 0.019207)/1.038415 = 0.93336,
  // half 1.96·sqrt(0.000475 + 0.000096)/1.038415 = 0.045104 -> [0.8883, 0.9785].
  auto w = runtime::wilsonInterval95(95, 100);
  EXPECT_NEAR(w[0], 0.8883, 5e-4);
  EXPECT_NEAR(w[1], 0.9785, 5e-4);
  // 0/10: centre = half = (z²/20)/(1 + z²/10) = 0.13877 -> [0, 0.2775].
  w = runtime::wilsonInterval95(0, 10);
  EXPECT_DOUBLE_EQ(w[0], 0.0);
  EXPECT_NEAR(w[1], 0.2775, 5e-4);
  // 10/10 mirrors it: [0.7225, 1].
  w = runtime::wilsonInterval95(10, 10);
  EXPECT_NEAR(w[0], 0.7225, 5e-4);
  EXPECT_NEAR(w[1], 1.0, 1e-12);
  // 50/100: centre 0.5, half 1.96·sqrt(0.0025 + 0.000096)/1.038415 = 0.09617.
  w = runtime::wilsonInterval95(50, 100);
  EXPECT_NEAR(w[0], 0.4038, 5e-4);
  EXPECT_NEAR(w[1], 0.5962, 5e-4);
  EXPECT_NEAR(w[0] + w[1], 1.0, 1e-12);  // symmetric
  // No trials: the whole range.
  w = runtime::wilsonInterval95(0, 0);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_EQ(w[1], 1.0);
  // Narrower with more trials, always containing the point estimate.
  const auto small = runtime::wilsonInterval95(8, 10), large = runtime::wilsonInterval95(800, 1000);
  EXPECT_LT(large[1] - large[0], small[1] - small[0]);
  EXPECT_LT(large[0], 0.8);
  EXPECT_GT(large[1], 0.8);
}

TEST(TaskSeeds, LayoutAndDisjointStreams) {
  // Stream in the top byte, the run seed's low 24 bits next, the index below.
  EXPECT_EQ(runtime::taskSeed(runtime::TaskStream::Training, 1, 2), 0x0100000100000002ULL);
  EXPECT_EQ(runtime::taskSeed(runtime::TaskStream::Test, 0xABCDEF, 0xFFFFFFFFu),
            0x03ABCDEFFFFFFFFFULL);
  std::set<std::uint64_t> seen;
  std::size_t total = 0;
  for (runtime::TaskStream s : {runtime::TaskStream::Training, runtime::TaskStream::EvaluationCurve,
                                runtime::TaskStream::Test})
    for (std::uint32_t run : {0u, 1u, 7u, 0xFFFFFFu})
      for (std::uint32_t i = 0; i < 1000; ++i) {
        seen.insert(runtime::taskSeed(s, run, i));
        ++total;
      }
  EXPECT_EQ(seen.size(), total);  // no two (stream, run, index) share a seed
  // Streams never overlap whatever the indices: the top byte differs.
  EXPECT_NE(runtime::taskSeed(runtime::TaskStream::Training, 5, 0xFFFFFFFFu) >> 56,
            runtime::taskSeed(runtime::TaskStream::EvaluationCurve, 5, 0) >> 56);
}

}  // namespace
}  // namespace qplan
