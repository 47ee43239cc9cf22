// A replay buffer that samples only its newest `newest` entries (default 4),
// by design: a legitimate buffer that does not sample the whole buffer, so it
// declares samples_whole_buffer false and check-plugin skips the coverage
// check (tests/plugin/test_cli_checks.cpp). Params for the tests:
// `declares_whole_buffer: true` makes it claim coverage it lacks (the check
// must fail), `allocates: true` makes sample() allocate (the allocation
// checker must fail it).
#include <algorithm>
#include <memory>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/plugin.hpp"
#include "qplan/replay_buffer.hpp"

namespace qplan_test {

class RecentReplay final : public qplan::ReplayBuffer {
 public:
  void configure(qplan::Params& params, int observation_dim) override {
    capacity_ = static_cast<std::size_t>(params.getIntIn("capacity", 1, 1000000, 100));
    newest_ = static_cast<std::size_t>(params.getIntIn("newest", 1, 1000000, 4));
    declares_whole_buffer_ = params.getBool("declares_whole_buffer", false);
    allocates_ = params.getBool("allocates", false);
    qplan::Transition empty;
    empty.observation = Eigen::VectorXd::Zero(observation_dim);
    empty.next_observation = Eigen::VectorXd::Zero(observation_dim);
    slots_.assign(capacity_, empty);
    dim_ = observation_dim;
    size_ = next_ = 0;
  }
  qplan::ReplaySpecs specs() const override {
    qplan::ReplaySpecs s;
    s.samples_whole_buffer = declares_whole_buffer_;
    return s;
  }
  void add(const qplan::Transition& t) override {
    slots_[next_] = t;  // same sizes: no allocation
    next_ = (next_ + 1) % capacity_;
    if (size_ < capacity_) ++size_;
  }
  void sample(int batch_size, qplan::Rng& rng, qplan::Batch& out) override {
    if (allocates_) scratch_ = std::make_unique<std::vector<double>>(16);
    out.resize(dim_, batch_size);
    const std::size_t window = std::min(newest_, size_);
    for (int k = 0; k < batch_size; ++k) {
      const std::size_t back = 1 + rng.uniformIndex(window);
      const std::size_t slot = (next_ + capacity_ - back) % capacity_;
      const qplan::Transition& t = slots_[slot];
      out.observations.col(k) = t.observation;
      out.next_observations.col(k) = t.next_observation;
      out.actions(k) = t.action;
      out.rewards(k) = t.reward;
      out.terminated(k) = t.terminated ? 1.0 : 0.0;
      out.next_masks[static_cast<std::size_t>(k)] = t.next_mask;
      out.indices[static_cast<std::size_t>(k)] = slot;
      out.weights(k) = 1.0;
    }
  }
  void updatePriorities(const std::vector<std::size_t>&,
                        const Eigen::Ref<const Eigen::VectorXd>&) override {}
  std::size_t size() const override { return size_; }
  std::size_t capacity() const override { return capacity_; }

 private:
  std::size_t capacity_ = 0, newest_ = 4, size_ = 0, next_ = 0;
  int dim_ = 0;
  bool declares_whole_buffer_ = false, allocates_ = false;
  std::vector<qplan::Transition> slots_;
  std::unique_ptr<std::vector<double>> scratch_;
};

}  // namespace qplan_test

QPLAN_REGISTER_PLUGIN(qplan_test::RecentReplay, qplan::ReplayBuffer, "recent_replay", "0.0.1",
                      "test: samples only its newest entries")
