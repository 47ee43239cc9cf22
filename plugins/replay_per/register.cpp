#include "prioritized_replay.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::PrioritizedReplay, qplan::ReplayBuffer, "replay_per", "1.0.0",
                      "Proportional prioritised replay on a SumTree (paper §4.3)")
