// A feature augmenter that is valid except for one thing, chosen at compile
// time; `qplan check-plugin` must refuse each (tests/plugin/test_check_augmenter.cpp):
//   TEST_AUGMENTER_OUT_OF_BOUNDS  feature 1 reads 2 (bounds [0, 1]) when the heading is 3
//   TEST_AUGMENTER_NAN            feature 1 reads NaN when the heading is 5
//   TEST_AUGMENTER_DRIFTING       feature 0 alternates between 0 and 1 from call to call
#include <atomic>
#include <limits>

#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/plugin.hpp"

#ifndef TEST_PLUGIN_NAME
#error "define TEST_PLUGIN_NAME"
#endif

namespace qplan_test {

class BrokenAugmenter final : public qplan::grid::FeatureAugmenter {
 public:
  void configure(qplan::Params& params) override {
    scale_ = params.getDoubleIn("scale", 0.0, 1.0, 1.0);
  }
  qplan::BoxSpace features() const override {
    qplan::BoxSpace space;
    space.low = Eigen::VectorXd::Zero(2);
    space.high = Eigen::VectorXd::Ones(2);
    space.names = {"facing_east", "facing_north"};
    return space;
  }
  void write(const qplan::grid::AugmenterInput& input,
             Eigen::Ref<Eigen::VectorXd> out) const override {
    out(0) = input.pose.heading == 0 ? scale_ : 0.0;
    out(1) = input.pose.heading == 2 ? scale_ : 0.0;
#if defined(TEST_AUGMENTER_OUT_OF_BOUNDS)
    if (input.pose.heading == 3) out(1) = 2.0;
#elif defined(TEST_AUGMENTER_NAN)
    if (input.pose.heading == 5) out(1) = std::numeric_limits<double>::quiet_NaN();
#elif defined(TEST_AUGMENTER_DRIFTING)
    out(0) = static_cast<double>(calls_++ % 2);
#endif
  }

 private:
  double scale_ = 1.0;
  mutable std::atomic<long> calls_{0};
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::BrokenAugmenter, qplan::grid::FeatureAugmenter, TEST_PLUGIN_NAME,
                      "0.0.1", "test: a feature augmenter with one defect")
