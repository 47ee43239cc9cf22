#include "point_world.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::PointWorld, qplan::Environment, "point_world", "1.0.0",
                      "A continuous 2-D point robot among disc obstacles (not a grid)")
