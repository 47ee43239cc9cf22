#include "heading_one_hot.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::HeadingOneHot, qplan::grid::FeatureAugmenter,
                      "heading_one_hot", "1.0.0",
                      "Feature augmenter: the robot's lattice heading as 8 one-hot features")
