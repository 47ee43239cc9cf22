#include "qplan/plugin.hpp"
#include "range_sensor.hpp"

QPLAN_REGISTER_PLUGIN(range_sensor::RangeSensor, qplan::Sensor, "range8", "1.0.0",
                      "8 range rays at 45 degree steps plus goal distance and bearing")
