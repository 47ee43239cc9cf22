#include "ego_patch_sensor.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::EgoPatchSensor, qplan::Sensor, "ego_patch", "1.0.0",
                      "sector3 plus egocentric one-hot goal and occupancy patches (qplan)")
