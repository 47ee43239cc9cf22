#include "double_q_tabular.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::DoubleQTabular, qplan::Policy, "double_q_tabular", "1.0.0",
                      "Tabular Double Q-learning (van Hasselt 2010): the paper's baseline")
