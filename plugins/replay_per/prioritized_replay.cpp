#include "prioritized_replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "qplan/memory_budget.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {

// ---- RankOrder ---------------------------------------------------------------

void RankOrder::reset(std::size_t capacity) {
  if (capacity >= kNil) throw std::invalid_argument("RankOrder: capacity too large");
  nodes_.assign(capacity, Node());
  root_ = kNil;
  clock_ = 0;
}

void RankOrder::checkSlot(std::size_t slot, const char* what) const {
  if (slot >= nodes_.size())
    throw std::out_of_range(std::string("RankOrder::") + what + ": slot out of range");
}

std::uint32_t RankOrder::merge(std::uint32_t a, std::uint32_t b) {
  if (a == kNil) return b;
  if (b == kNil) return a;
  if (nodes_[a].heap >= nodes_[b].heap) {
    nodes_[a].right = merge(nodes_[a].right, b);
    pull(a);
    return a;
  }
  nodes_[b].left = merge(a, nodes_[b].left);
  pull(b);
  return b;
}

void RankOrder::split(std::uint32_t t, std::uint32_t pivot, std::uint32_t& before_pivot,
                      std::uint32_t& rest) {
  if (t == kNil) {
    before_pivot = rest = kNil;
    return;
  }
  if (before(t, pivot)) {
    split(nodes_[t].right, pivot, nodes_[t].right, rest);
    before_pivot = t;
  } else {
    split(nodes_[t].left, pivot, before_pivot, nodes_[t].left);
    rest = t;
  }
  pull(t);
}

void RankOrder::insert(std::size_t slot, double priority) {
  checkSlot(slot, "insert");
  if (nodes_[slot].linked) throw std::logic_error("RankOrder::insert: slot already present");
  if (std::isnan(priority)) throw std::invalid_argument("RankOrder::insert: NaN priority");
  const auto s = static_cast<std::uint32_t>(slot);
  Node& n = nodes_[slot];
  n.priority = priority;
  n.stamp = ++clock_;
  std::uint64_t mix = (static_cast<std::uint64_t>(slot) << 32) ^ n.stamp;
  n.heap = splitmix64(mix);
  n.left = n.right = kNil;
  n.count = 1;
  n.linked = true;
  std::uint32_t head = kNil, tail = kNil;
  split(root_, s, head, tail);
  root_ = merge(merge(head, s), tail);
}

std::uint32_t RankOrder::eraseFrom(std::uint32_t t, std::uint32_t slot) {
  if (t == slot) return merge(nodes_[t].left, nodes_[t].right);
  if (before(slot, t)) {
    nodes_[t].left = eraseFrom(nodes_[t].left, slot);
  } else {
    nodes_[t].right = eraseFrom(nodes_[t].right, slot);
  }
  --nodes_[t].count;
  return t;
}

void RankOrder::erase(std::size_t slot) {
  checkSlot(slot, "erase");
  if (!nodes_[slot].linked) throw std::logic_error("RankOrder::erase: slot not present");
  root_ = eraseFrom(root_, static_cast<std::uint32_t>(slot));
  Node& n = nodes_[slot];
  n.left = n.right = kNil;
  n.count = 0;
  n.linked = false;
}

std::size_t RankOrder::rankOf(std::size_t slot) const {
  checkSlot(slot, "rankOf");
  if (!nodes_[slot].linked) throw std::logic_error("RankOrder::rankOf: slot not present");
  const auto s = static_cast<std::uint32_t>(slot);
  std::size_t before_s = 0;
  std::uint32_t t = root_;
  while (t != s) {
    if (before(s, t)) {
      t = nodes_[t].left;
    } else {
      before_s += count(nodes_[t].left) + 1u;
      t = nodes_[t].right;
    }
  }
  return before_s + count(nodes_[s].left) + 1u;
}

std::size_t RankOrder::slotAt(std::size_t rank) const {
  if (rank < 1 || rank > size()) throw std::out_of_range("RankOrder::slotAt: rank out of range");
  std::uint32_t t = root_;
  for (;;) {
    const std::size_t left = count(nodes_[t].left);
    if (rank <= left) {
      t = nodes_[t].left;
    } else if (rank == left + 1) {
      return t;
    } else {
      rank -= left + 1;
      t = nodes_[t].right;
    }
  }
}

double RankOrder::priority(std::size_t slot) const {
  checkSlot(slot, "priority");
  return nodes_[slot].priority;
}

// ---- PrioritizedReplay -------------------------------------------------------

void PrioritizedReplay::configure(Params& params, int observation_dim) {
  const auto capacity = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 20000));
  const std::string variant = params.getChoice("variant", {"proportional", "rank"}, "proportional");
  const double alpha = params.getDoubleIn("alpha", 0.0, 10.0, 0.6);
  const double beta_start = params.getDoubleIn("beta_start", 0.0, 1.0, 0.4);
  const double epsilon = params.getDoubleIn("priority_epsilon", 1e-12, 1e9, 1e-3);
  const double clip = params.getDoubleIn("priority_clip", 0.0, 1e12, 0.0);
  if (clip > 0.0 && clip < epsilon)
    params.fail("priority_clip",
                "must be 0 (no clip) or at least priority_epsilon, or every priority is the clip");
  // The ring, plus the SumTree or the rank order's nodes and cumulative masses.
  const double per_slot = variant == "rank" ? RankOrder::bytesPerSlot() + sizeof(double)
                                            : SumTree<double>::bytesPerLeaf();
  requireMemory(params, "capacity",
                static_cast<double>(capacity) *
                    (replay::TransitionRing::bytesPerTransition(observation_dim) + per_slot),
                "a buffer of " + std::to_string(capacity) + " transitions of " +
                    std::to_string(observation_dim) + " features");
  // Everything is valid: only now change state.
  ring_.reset(capacity, observation_dim);
  variant_ = variant == "rank" ? Variant::Rank : Variant::Proportional;
  alpha_ = alpha;
  beta_start_ = beta_start;
  beta_ = beta_start_;
  epsilon_ = epsilon;
  clip_ = clip;
  setMaxPriority(clip_ > 0.0 ? std::min(1.0, clip_) : 1.0);  // p of a new sample, so far
  if (variant_ == Variant::Proportional) {
    tree_.reset(capacity);
    log_leaf_.assign(capacity, 0.0);
    order_ = RankOrder();
    rank_mass_ = std::vector<double>();
  } else {
    tree_ = SumTree<double>();
    log_leaf_ = std::vector<double>();
    order_.reset(capacity);
    rank_mass_.assign(capacity + 1, 0.0);
  }
}

double PrioritizedReplay::priorityOf(double td_error) const {
  double p = std::fabs(td_error) + epsilon_;
  if (clip_ > 0.0) p = std::min(p, clip_);
  return p;
}

void PrioritizedReplay::add(const Transition& t) {
  if (variant_ == Variant::Proportional) {
    const std::size_t slot = ring_.add(t);
    log_leaf_[slot] = new_log_leaf_;
    tree_.set(slot, new_leaf_);
    return;
  }
  const std::size_t before = ring_.size();
  const std::size_t slot = ring_.add(t);          // throws, storing nothing, on a bad transition
  if (order_.contains(slot)) order_.erase(slot);  // overwriting the oldest
  order_.insert(slot, max_priority_);             // ties go to the newest: rank 1
  if (ring_.size() > before)
    rank_mass_[ring_.size()] = rank_mass_[before] + rankWeight(ring_.size());
}

void PrioritizedReplay::setProgress(double fraction) {
  fraction = std::min(1.0, std::max(0.0, fraction));
  beta_ = beta_start_ + (1.0 - beta_start_) * fraction;
}

std::size_t PrioritizedReplay::rankForMass(double mass) const {
  const std::size_t n = ring_.size();
  // The first r in [1, n] with C(r) > mass, i.e. C(r-1) <= mass < C(r).
  const auto first = rank_mass_.begin() + 1;
  const auto last = rank_mass_.begin() + static_cast<std::ptrdiff_t>(n) + 1;
  const auto it = std::upper_bound(first, last, mass);
  return std::min(static_cast<std::size_t>(it - rank_mass_.begin()), n);
}

void PrioritizedReplay::sample(int batch_size, Rng& rng, Batch& out) {
  if (ring_.size() == 0) throw std::logic_error("replay_per: sample() from an empty buffer");
  if (batch_size <= 0) throw std::invalid_argument("replay_per: batch_size must be positive");
  out.resize(ring_.observationDim(), batch_size);
  if (variant_ == Variant::Proportional) {
    const double total = tree_.total();
    const double least_log = log_leaf_[tree_.minimumLeaf()];
    const double last_mass = std::nextafter(total, 0.0);
    const double segment = total / batch_size;
    // Chunks of kChunk draws: the masses first (in the order the Rng gives
    // them), then all their descents together, then the copies and weights, their
    // reads prefetched.
    double mass[kChunk];
    std::size_t leaf[kChunk];
    for (int first = 0; first < batch_size; first += kChunk) {
      const int n = std::min(kChunk, batch_size - first);
      for (int k = 0; k < n; ++k) {
        // Stratified: one draw per equal-mass segment, as in Schaul et al.
        mass[k] = std::min((first + k + rng.uniform01()) * segment, last_mass);
      }
      tree_.findBatch(mass, static_cast<std::size_t>(n), leaf);
      for (int k = 0; k < n; ++k) {
        leaf[k] = std::min(leaf[k], ring_.size() - 1);
        ring_.prefetch(leaf[k]);  // all the chunk's reads in flight at once
        __builtin_prefetch(&log_leaf_[leaf[k]]);
        tree_.prefetch(leaf[k]);  // for updatePriorities(), which follows with these slots
      }
      for (int k = 0; k < n; ++k) {
        const std::size_t slot = leaf[k];
        ring_.copyTo(slot, first + k, out);
        // (N·P_i)^-β / (N·P_min)^-β = exp(-β (ln q_i - ln q_min)), P = q / total.
        out.weights(first + k) = importanceWeightFromLogs(log_leaf_[slot], least_log, beta_);
      }
    }
    return;
  }
  const std::size_t n = ring_.size();
  const double total = rank_mass_[n];
  const double least = rankWeight(n);  // the least likely sample has rank N
  const double segment = total / batch_size;
  for (int k = 0; k < batch_size; ++k) {
    const double mass = std::min((k + rng.uniform01()) * segment, std::nextafter(total, 0.0));
    const std::size_t rank = rankForMass(mass);
    ring_.copyTo(order_.slotAt(rank), k, out);
    out.weights(k) = importanceWeight(rankWeight(rank), least, beta_);
  }
}

void PrioritizedReplay::updatePriorities(const std::vector<std::size_t>& indices,
                                         const Eigen::Ref<const Eigen::VectorXd>& td_errors) {
  if (static_cast<Eigen::Index>(indices.size()) != td_errors.size())
    throw std::invalid_argument("replay_per: indices and td_errors differ in size");
  // Validate everything first, so that a bad entry leaves the buffer unchanged.
  double largest = 0.0;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= ring_.size()) throw std::out_of_range("replay_per: index out of range");
    const double td = td_errors(static_cast<Eigen::Index>(k));
    if (!std::isfinite(td)) throw std::invalid_argument("replay_per: non-finite TD error");
    largest = std::max(largest, priorityOf(td));
  }
  // p^α is non-decreasing in p (α >= 0): if the largest is finite, all are.
  if (variant_ == Variant::Proportional && !indices.empty() &&
      !std::isfinite(std::exp(alpha_ * std::log(largest))))
    throw std::invalid_argument("replay_per: TD error too large: p^alpha overflows");
  if (variant_ == Variant::Proportional) {
    // Chunks of kChunk leaves: their α ln p and p^α, then one batched tree
    // update. In index order, so a repeated index keeps its last value in
    // both log_leaf_ and the tree.
    double q[kChunk];
    for (std::size_t first = 0; first < indices.size(); first += kChunk) {
      const std::size_t n = std::min(static_cast<std::size_t>(kChunk), indices.size() - first);
      for (std::size_t k = 0; k < n; ++k) {
        const double log_q =
            alpha_ * std::log(priorityOf(td_errors(static_cast<Eigen::Index>(first + k))));
        log_leaf_[indices[first + k]] = log_q;
        q[k] = std::exp(log_q);
      }
      tree_.setBatch(indices.data() + first, q, n);
    }
  } else {
    for (std::size_t k = 0; k < indices.size(); ++k) {
      order_.erase(indices[k]);
      order_.insert(indices[k], priorityOf(td_errors(static_cast<Eigen::Index>(k))));
    }
  }
  if (largest > max_priority_) setMaxPriority(largest);
}

void PrioritizedReplay::setMaxPriority(double p) {
  max_priority_ = p;
  new_log_leaf_ = alpha_ * std::log(p);
  new_leaf_ = std::exp(new_log_leaf_);
}

double PrioritizedReplay::probability(std::size_t slot) const {
  if (slot >= ring_.size()) return 0.0;
  if (variant_ == Variant::Proportional) return tree_.get(slot) / tree_.total();
  return rankWeight(order_.rankOf(slot)) / rank_mass_[ring_.size()];
}

std::size_t PrioritizedReplay::rankOf(std::size_t slot) const {
  if (variant_ != Variant::Rank) throw std::logic_error("replay_per: rankOf() needs variant rank");
  if (slot >= ring_.size()) throw std::out_of_range("replay_per: rankOf(): slot holds nothing");
  return order_.rankOf(slot);
}

}  // namespace qplan::plugins
