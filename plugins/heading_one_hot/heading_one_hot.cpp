#include "heading_one_hot.hpp"

#include <string>

#include "qplan/grid/motion.hpp"

namespace qplan::plugins {

void HeadingOneHot::configure(Params& /*params*/) {}

BoxSpace HeadingOneHot::features() const {
  BoxSpace space;
  space.low = Eigen::VectorXd::Zero(grid::kHeadings);
  space.high = Eigen::VectorXd::Ones(grid::kHeadings);
  for (int h = 0; h < grid::kHeadings; ++h)
    space.names.push_back("heading_is_" + std::to_string(h));
  return space;
}

void HeadingOneHot::write(const grid::AugmenterInput& input,
                          Eigen::Ref<Eigen::VectorXd> out) const {
  out.setZero();
  out(input.pose.heading) = 1.0;
}

}  // namespace qplan::plugins
