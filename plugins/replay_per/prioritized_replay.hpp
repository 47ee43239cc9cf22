#pragma once
// Prioritised experience replay (Schaul et al. 2016; paper §4.3), two variants
// chosen by `variant`: proportional (eq. 10, P ∝ p^α over a SumTree) and rank
// (eq. 11, P ∝ rank^-α, ranks kept exact by RankOrder, an order-statistics
// treap). The formulas, the stratified draw, new samples' priority and the
// importance weights: plugins/replay_per/README.md, "The two variants".
//
// Contract: P(i) is exactly eq. 10 or eq. 11 after every update; importance
// weights w_i = (N·P(i))^-β / max_j w_j, β annealed linearly from beta_start
// to 1 by setProgress(fraction). add/update O(log N), sample O(log N) per
// draw. Neither add(), sample() (once `out` is sized) nor updatePriorities()
// allocates. One thread (the ReplayBuffer contract).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/replay/transition_ring.hpp"
#include "qplan/replay_buffer.hpp"
#include "sum_tree.hpp"

namespace qplan::plugins {

/// Importance weight of a sample with probability `p`, normalised by the
/// weight of the least likely sample (`p_min`). Both may share any positive
/// normalisation constant, which cancels (the proportional variant passes
/// the unnormalised leaves p^α).
inline double importanceWeight(double p, double p_min, double beta);
/// The same from log q and log q_min, q ∝ p: exp(-β (log q - log q_min)),
/// at most 1 (a q that equals q_min but came from another log rounds to it).
inline double importanceWeightFromLogs(double log_q, double log_q_min, double beta);

/// Slots 0..capacity-1 (each present at most once) in descending order of a
/// priority; among equal priorities the most recently inserted comes first.
/// An order-statistics treap stored in one array sized by reset(), node i
/// being slot i; the treap's heap keys are a hash of (slot, insertion count),
/// so it is deterministic. Every operation is O(log n) expected and none
/// allocates.
class RankOrder {
 public:
  void reset(std::size_t capacity);
  /// Bytes reset() allocates per slot.
  static constexpr std::size_t bytesPerSlot() { return sizeof(Node); }
  std::size_t capacity() const { return nodes_.size(); }
  std::size_t size() const { return count(root_); }
  bool contains(std::size_t slot) const { return slot < nodes_.size() && nodes_[slot].linked; }
  /// Inserts an absent slot; it ranks before every slot of equal priority.
  void insert(std::size_t slot, double priority);
  /// Removes a present slot.
  void erase(std::size_t slot);
  /// 1-based rank of a present slot (1 = largest priority).
  std::size_t rankOf(std::size_t slot) const;
  /// The slot of 1-based rank `rank`, in [1, size()].
  std::size_t slotAt(std::size_t rank) const;
  double priority(std::size_t slot) const;
  /// Every node (links, counts, priorities, stamps) and the clock, for
  /// checkpoints; loadState() restores the identical treap.
  void saveState(StateWriter& out) const;
  void loadState(const StateReader& in);

 private:
  static constexpr std::uint32_t kNil = 0xFFFFFFFFu;
  struct Node {
    double priority = 0.0;
    std::uint64_t stamp = 0;  // insertion count: later ranks first among ties
    std::uint64_t heap = 0;   // treap key: a parent's is >= its children's
    std::uint32_t left = kNil;
    std::uint32_t right = kNil;
    std::uint32_t count = 0;  // nodes in this subtree
    bool linked = false;
  };

  std::uint32_t count(std::uint32_t t) const { return t == kNil ? 0u : nodes_[t].count; }
  /// Strict total order: a ranks before b.
  bool before(std::uint32_t a, std::uint32_t b) const {
    const Node& x = nodes_[a];
    const Node& y = nodes_[b];
    return x.priority > y.priority || (x.priority == y.priority && x.stamp > y.stamp);
  }
  void pull(std::uint32_t t) {
    nodes_[t].count = 1 + count(nodes_[t].left) + count(nodes_[t].right);
  }
  /// Every node of `a` ranks before every node of `b`.
  std::uint32_t merge(std::uint32_t a, std::uint32_t b);
  /// Splits `t` into the nodes that rank before `pivot` and the others.
  void split(std::uint32_t t, std::uint32_t pivot, std::uint32_t& before_pivot,
             std::uint32_t& rest);
  std::uint32_t eraseFrom(std::uint32_t t, std::uint32_t slot);
  void checkSlot(std::size_t slot, const char* what) const;

  std::vector<Node> nodes_;
  std::uint32_t root_ = kNil;
  std::uint64_t clock_ = 0;
};

class PrioritizedReplay final : public ReplayBuffer {
 public:
  enum class Variant { Proportional, Rank };

  void configure(Params& params, int observation_dim) override;
  ReplaySpecs specs() const override {
    ReplaySpecs s;
    s.prioritised = true;
    s.resumable = true;
    s.samples_whole_buffer = true;
    return s;
  }
  void add(const Transition& transition) override;
  void sample(int batch_size, Rng& rng, Batch& out) override;
  /// Throws (changing nothing) on a size mismatch, an index >= size() or a
  /// non-finite TD error or priority.
  void updatePriorities(const std::vector<std::size_t>& indices,
                        const Eigen::Ref<const Eigen::VectorXd>& td_errors) override;
  std::size_t size() const override { return ring_.size(); }
  std::size_t capacity() const override { return ring_.capacity(); }
  void setProgress(double fraction) override;
  /// Ring, priorities (sum tree leaves or rank order), max priority, β and
  /// the rank masses (checkpoint.cpp).
  void saveCheckpoint(const std::string& path) const override;
  void loadCheckpoint(const std::string& path) override;

  Variant variant() const { return variant_; }
  /// P(slot) as sample() draws it; 0 for a slot that holds nothing.
  double probability(std::size_t slot) const;
  /// Rank variant only: 1-based rank of a stored slot (1 = largest |δ|).
  std::size_t rankOf(std::size_t slot) const;
  double alpha() const { return alpha_; }
  double beta() const { return beta_; }

 private:
  /// Draws and updates are done kChunk at a time, in buffers on the stack.
  static constexpr int kChunk = 256;
  double priorityOf(double td_error) const;
  /// Sets max_priority_ and the leaf value it gives a new sample.
  void setMaxPriority(double p);
  double rankWeight(std::size_t rank) const { return std::pow(static_cast<double>(rank), -alpha_); }
  /// The 1-based rank whose segment of rank_mass_ holds `mass` in [0, C(N)).
  std::size_t rankForMass(double mass) const;

  Variant variant_ = Variant::Proportional;
  double alpha_ = 0.6;
  double beta_start_ = 0.4;
  double beta_ = 0.4;
  double epsilon_ = 1e-3;
  double clip_ = 0.0;  // 0: no clip
  double max_priority_ = 1.0;
  double new_log_leaf_ = 0.0;  // α ln max_priority_: a new sample's log_leaf_
  double new_leaf_ = 1.0;      // exp(new_log_leaf_): a new sample's leaf in tree_
  replay::TransitionRing ring_;
  SumTree<double> tree_;  // proportional: p_i^α = exp(log_leaf_[i]) per slot
  // proportional: α ln p_i per slot, whence tree_'s leaves and the weights.
  std::vector<double> log_leaf_;
  RankOrder order_;  // rank: the slots by p_i
  // rank: rank_mass_[r] = Σ_{j=1..r} j^-α, filled up to size() as it grows.
  std::vector<double> rank_mass_;
};

inline double importanceWeight(double p, double p_min, double beta) {
  return std::pow(p / p_min, -beta);  // (N·p)^-β / (N·p_min)^-β
}

inline double importanceWeightFromLogs(double log_q, double log_q_min, double beta) {
  return std::min(1.0, std::exp(-beta * (log_q - log_q_min)));
}

}  // namespace qplan::plugins
