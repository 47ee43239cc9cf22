#include "prioritized_replay.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(
    qplan::plugins::PrioritizedReplay, qplan::ReplayBuffer, "replay_per", "1.0.0",
    "Prioritised replay: proportional on a SumTree or rank-based (paper §4.3, eqs. 10-11)")
