#include "qplan/plugin.hpp"
#include "uniform_replay.hpp"

QPLAN_REGISTER_PLUGIN(qplan::plugins::UniformReplay, qplan::ReplayBuffer, "replay_uniform", "1.0.0",
                      "Ring buffer with uniform sampling")
