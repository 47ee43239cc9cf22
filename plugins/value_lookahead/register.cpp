#include "qplan/plugin.hpp"
#include "value_lookahead.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::ValueLookahead, qplan::Policy, "value_lookahead", "1.0.0",
                      "a state-value network acting by one-step look-ahead over a crowd world's "
                      "predicted step (CADRL/SARL)")
