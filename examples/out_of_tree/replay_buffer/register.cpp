#include "fifo_replay.hpp"
#include "qplan/plugin.hpp"

QPLAN_REGISTER_PLUGIN(replay_fifo::FifoReplay, qplan::ReplayBuffer, "replay_fifo", "1.0.0",
                      "FIFO ring, uniform sampling without replacement within a batch")
