// heading_one_hot linked directly: its features, one test per heading, and
// its (empty) parameter set.
#include <gtest/gtest.h>

#include "heading_one_hot.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/plugin_loader.hpp"

namespace qplan::plugins {
namespace {

/// No cell is visited: the augmenter reads the pose only.
class NothingVisited final : public grid::VisitedCells {
 public:
  bool visited(int, int) const override { return false; }
};

TEST(HeadingOneHot, DeclaresEightNamedFeaturesInZeroOne) {
  const BoxSpace f = HeadingOneHot().features();
  ASSERT_EQ(f.dim(), 8);
  ASSERT_EQ(f.high.size(), 8);
  ASSERT_EQ(f.names.size(), 8u);
  for (int h = 0; h < 8; ++h) {
    EXPECT_EQ(f.low(h), 0.0);
    EXPECT_EQ(f.high(h), 1.0);
    EXPECT_EQ(f.names[static_cast<std::size_t>(h)], "heading_is_" + std::to_string(h));
  }
}

class HeadingOneHotAtHeading : public ::testing::TestWithParam<int> {};

TEST_P(HeadingOneHotAtHeading, WritesOneForItsHeadingOnly) {
  const int heading = GetParam();
  HeadingOneHot augmenter;
  Params params("augmenters entry");
  configurePlugin("heading_one_hot", params, [&] { augmenter.configure(params); });
  const NothingVisited nothing;
  const SensorSpec sensor_spec;
  const Eigen::VectorXd sensor_features = Eigen::VectorXd::Constant(5, 0.25);
  // Anywhere, toward any goal: only the heading counts.
  for (const GridPose pose : {GridPose{3, 4, heading}, GridPose{-7, 12, heading}}) {
    const Pose2D world_pose{pose.x + 0.5, pose.y + 0.5, heading * M_PI / 4};
    const Eigen::Vector2d goal(10.5, 2.5);
    const grid::AugmenterInput input{pose,        {10, 2},         world_pose, goal,
                                     sensor_spec, sensor_features, nothing};
    Eigen::VectorXd out = Eigen::VectorXd::Constant(8, -1.0);  // every value must be written
    augmenter.write(input, out);
    for (int h = 0; h < grid::kHeadings; ++h)
      EXPECT_EQ(out(h), h == heading ? 1.0 : 0.0) << "feature heading_is_" << h;
  }
}

INSTANTIATE_TEST_SUITE_P(AllHeadings, HeadingOneHotAtHeading, ::testing::Range(0, grid::kHeadings),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return "heading_" + std::to_string(param.param);
                         });

TEST(HeadingOneHot, HasNoParametersSoAnyKeyIsRefused) {
  HeadingOneHot augmenter;
  Params params("augmenters entry");
  params.set("headings", 8);
  try {
    configurePlugin("heading_one_hot", params, [&] { augmenter.configure(params); });
    FAIL() << "an unknown key was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("headings"), std::string::npos) << what;
    EXPECT_NE(what.find("heading_one_hot"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace qplan::plugins
