#include "grid_env.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::GridEnv, qplan::Environment, "grid_env", "1.0.0",
                      "The paper's grid world: 3 heading-relative actions, eq. 8 reward, masks")
