#pragma once
// heading_one_hot: the robot's lattice heading as eight one-hot features
// (README.md). A feature augmenter (qplan/grid/feature_augmenter.hpp).
#include "qplan/grid/feature_augmenter.hpp"

namespace qplan::plugins {

class HeadingOneHot final : public grid::FeatureAugmenter {
 public:
  /// No parameters: any key of its `augmenters` entry but `plugin` is refused.
  void configure(Params& params) override;
  /// heading_is_0 .. heading_is_7, each in [0, 1].
  BoxSpace features() const override;
  /// 1 for the pose's heading (0..7, h·45° CCW from +x), 0 for the others.
  void write(const grid::AugmenterInput& input, Eigen::Ref<Eigen::VectorXd> out) const override;
};

}  // namespace qplan::plugins
