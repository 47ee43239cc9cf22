#include "qplan/plugin.hpp"
#include "sector_sensor.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::SectorSensor, qplan::Sensor, "sector3", "1.0.0",
                      "The paper's 3-sector obstacle sensor plus goal distance and bearing")
