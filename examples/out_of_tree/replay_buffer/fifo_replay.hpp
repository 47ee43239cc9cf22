#pragma once
// replay_fifo: a FIFO experience memory written out of qplan's tree against
// the installed qplan (find_package(qplan)). It stores in qplan::replay's
// fixed-capacity ring (the oldest transition is overwritten once full, as
// ReplayBuffer::add requires); sample() draws uniformly, by default without
// replacement within a batch (a partial Fisher-Yates shuffle of a slot
// permutation kept across calls), so a batch never holds the same transition
// twice while the buffer has at least batch_size entries. Importance weights
// are all 1. No allocation in add() or sample() once the batch has been sized.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "qplan/replay/transition_ring.hpp"
#include "qplan/replay_buffer.hpp"

namespace replay_fifo {

class FifoReplay final : public qplan::ReplayBuffer {
 public:
  void configure(qplan::Params& params, int observation_dim) override;
  qplan::ReplaySpecs specs() const override {
    qplan::ReplaySpecs s;  // set by name, as OMPL sets PlannerSpecs
    s.prioritised = false;
    s.resumable = false;
    s.samples_whole_buffer = true;
    return s;
  }
  void add(const qplan::Transition& transition) override;
  void sample(int batch_size, qplan::Rng& rng, qplan::Batch& out) override;
  void updatePriorities(const std::vector<std::size_t>&,
                        const Eigen::Ref<const Eigen::VectorXd>&) override {}
  std::size_t size() const override { return ring_.size(); }
  std::size_t capacity() const override { return ring_.capacity(); }

 private:
  void copySlot(std::size_t slot, int column, qplan::Batch& out) const;

  qplan::replay::TransitionRing ring_;
  bool without_replacement_ = true;
  std::vector<std::size_t> permutation_;  // a permutation of 0 .. size()-1
};

}  // namespace replay_fifo
