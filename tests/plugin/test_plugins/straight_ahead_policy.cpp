// A policy that does not learn (tests of plugin ABI 4's Policy/Learner split):
// a scripted controller that takes the middle action of the action space
// ("forward" for the grid's 3 actions) when the mask allows it, otherwise the
// allowed action nearest to it (the lower on a tie). It has no parameters,
// needs no weights, is not a Learner, and acts alike in Explore and Greedy.
#include "qplan/errors.hpp"
#include "qplan/plugin.hpp"
#include "qplan/policy.hpp"

namespace qplan_test {

class StraightAheadPolicy final : public qplan::Policy {
 public:
  void configure(qplan::Params& params, const qplan::PolicyContext& context) override {
    actions_ = context.action_space.n;
    params.rejectUnusedKeys("straight_ahead");
  }
  qplan::PolicySpecs specs() const override {
    qplan::PolicySpecs s;
    s.supports_masks = true;
    s.needs_weights = false;
    return s;
  }
  int act(const Eigen::Ref<const Eigen::VectorXd>& /*observation*/, const qplan::ActionMask& mask,
          qplan::ActMode /*mode*/, qplan::Rng& /*rng*/) override {
    const int middle = (actions_ - 1) / 2;
    for (int d = 0; d < actions_; ++d) {
      if (middle - d >= 0 && mask.allowed(middle - d)) return middle - d;
      if (middle + d < actions_ && mask.allowed(middle + d)) return middle + d;
    }
    return mask.nth(0);  // precondition: !mask.none()
  }
  void save(const std::string& path) const override {
    throw qplan::PluginError(path + ": straight_ahead has no parameters to save");
  }
  void load(const std::string& path) override {
    throw qplan::PluginError(path + ": straight_ahead has no parameters to load");
  }

 private:
  int actions_ = 0;
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::StraightAheadPolicy, qplan::Policy, "straight_ahead", "0.0.1",
                      "test policy: the middle allowed action; does not learn, needs no weights")
