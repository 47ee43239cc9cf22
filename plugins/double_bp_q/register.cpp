#include "double_bp_q.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::DoubleBpQ, qplan::Policy, "double_bp_q", "1.0.0",
                      "Double BP Q: eval/target MLPs with a Double-DQN target (the paper's method)")
