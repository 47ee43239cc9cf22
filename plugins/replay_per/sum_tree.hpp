#pragma once
// A B-ary tree over `capacity` leaves that keeps the sum and the minimum of
// the leaves: prefix-sum search, total and minimum, single and batched leaf
// updates. Knows nothing of replay or plugins. Its cache-line layout:
// plugins/replay_per/README.md, "The sum tree".
//
// Determinism: every node is recomputed from its children alone, so the tree
// is a function of the leaf values (set() one by one and setBatch() give
// bit-identical trees in any order); the root total is the leaves' sum in a
// fixed B-ary order, within (depth · ε) relative of the exact sum. Leaves
// beyond `capacity` hold 0 and count as "never set" for the minimum.
//
// Thread safety: const members may run concurrently; set()/setBatch()/reset()
// need exclusive access. No member allocates except reset().
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "qplan/replay/cache_line_allocator.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace qplan::plugins {

template <class T, std::size_t kFanout = 64 / sizeof(T)>
class SumTree {
  static_assert(std::is_arithmetic_v<T>, "SumTree<T>: T must be an arithmetic type");
  static_assert(kFanout >= 2, "SumTree: fan-out must be at least 2");

 public:
  SumTree() = default;
  explicit SumTree(std::size_t capacity) { reset(capacity); }

  /// Heap bytes reset() allocates per leaf, an upper bound for any capacity.
  static constexpr std::size_t bytesPerLeaf() {
    // Leaves (value, value for the minimum), prefix sums (< 1 + 2/B per leaf
    // with padding), summaries and dirty flags per node, two lists of node
    // ids: generously.
    return 8 * sizeof(T) + 8;
  }

  void reset(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SumTree: capacity must be positive");
    // Nodes needed per level, bottom-up, until one node (the root) remains.
    std::vector<std::size_t> needed{(capacity + kFanout - 1) / kFanout};
    while (needed.back() > 1) needed.push_back((needed.back() + kFanout - 1) / kFanout);
    const std::size_t levels = needed.size();
    level_offset_.assign(levels + 1, 0);  // in nodes
    for (std::size_t l = 0; l < levels; ++l) {
      // Every child slot of the level above exists, so no index is checked.
      const std::size_t nodes = l == 0 ? 1 : needed[levels - l] * kFanout;
      level_offset_[l + 1] = level_offset_[l] + nodes;
    }
    capacity_ = capacity;
    const std::size_t nodes = level_offset_[levels];
    const std::size_t bottom_nodes = nodes - level_offset_[levels - 1];
    prefix_.assign(nodes * kFanout, T(0));
    summary_.assign(nodes, Summary{});
    leaf_.assign(bottom_nodes * kFanout, Leaf{});
    dirty_.assign(nodes, 0);
    touched_.assign(bottom_nodes, 0);
    parents_.assign(bottom_nodes, 0);
  }

  std::size_t capacity() const { return capacity_; }
  /// Levels of nodes, root included (1 for capacity <= B).
  std::size_t levels() const { return level_offset_.size() - 1; }
  T total() const { return summary_.empty() ? T(0) : summary_[0].total; }
  /// Minimum over leaves that were ever set (infinity, or the largest T for
  /// types without an infinity, if none was).
  T minimum() const { return summary_.empty() ? kUnset : summary_[0].minimum; }
  /// The first leaf whose value is minimum() (meaningful once a leaf is set).
  std::size_t minimumLeaf() const { return summary_.empty() ? 0 : summary_[0].argmin; }
  /// Leaf i (0 if never set).
  T get(std::size_t i) const {
    if (i >= capacity_) throw std::out_of_range("SumTree::get: index out of range");
    return leaf_[i].value;
  }

  /// Hints the cache to load what get(i) and set(i, ...) read (i < capacity).
  void prefetch(std::size_t i) const {
    __builtin_prefetch(&leaf_[i]);
    __builtin_prefetch(&summary_[level_offset_[levels() - 1] + i / kFanout]);
  }

  /// Sets leaf i to `value` (>= 0; NaN is rejected).
  void set(std::size_t i, T value) { setBatch(&i, &value, 1); }

  /// Sets leaf indices[k] to values[k] for k < n, in that order (a repeated
  /// index keeps its last value), then recomputes each ancestor once. Checks
  /// everything first: on a bad index or value it throws and changes nothing.
  void setBatch(const std::size_t* indices, const T* values, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      if (indices[k] >= capacity_) throw std::out_of_range("SumTree::set: index out of range");
      if (!(values[k] >= T(0))) throw std::invalid_argument("SumTree::set: negative priority");
    }
    const std::size_t bottom = levels() - 1;
    std::uint32_t* nodes = touched_.data();
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      leaf_[indices[k]] = Leaf{values[k], values[k]};
      mark(static_cast<std::uint32_t>(indices[k] / kFanout), bottom, nodes, count);
    }
    for (std::size_t c = 0; c < count; ++c) recomputeBottom(nodes[c]);
    for (std::size_t l = bottom; l > 0; --l) {
      std::uint32_t* parents = nodes == touched_.data() ? parents_.data() : touched_.data();
      std::size_t parent_count = 0;
      for (std::size_t c = 0; c < count; ++c) {
        dirty_[level_offset_[l] + nodes[c]] = 0;
        mark(nodes[c] / static_cast<std::uint32_t>(kFanout), l - 1, parents, parent_count);
      }
      for (std::size_t c = 0; c < parent_count; ++c) recomputeInner(l - 1, parents[c]);
      nodes = parents;
      count = parent_count;
    }
    for (std::size_t c = 0; c < count; ++c) dirty_[nodes[c]] = 0;  // the root
  }

  /// The leaf i with prefix(i) <= mass < prefix(i) + get(i), for mass in
  /// [0, total()); a mass >= total() finds the last leaf of non-zero value.
  /// Leaves of zero value are never returned while total() > 0 (rounding in
  /// the partial sums can only move the answer to a nearby non-zero leaf);
  /// 0 if total() is 0. One read of a node per level.
  std::size_t find(T mass) const {
    std::size_t out = 0;
    findBatch(&mass, 1, &out);
    return out;
  }

  /// out[k] = find(masses[k]) for k < n. The descents are interleaved a few
  /// at a time so that their memory reads overlap.
  void findBatch(const T* masses, std::size_t n, std::size_t* out) const {
    if (!(total() > T(0))) {
      std::fill(out, out + n, std::size_t{0});
      return;
    }
    constexpr std::size_t kLanes = 8;
    const std::size_t depth = levels();
    for (std::size_t first = 0; first < n; first += kLanes) {
      const std::size_t lanes = std::min(kLanes, n - first);
      T mass[kLanes];
      std::size_t node[kLanes];
      for (std::size_t k = 0; k < lanes; ++k) {
        mass[k] = masses[first + k];
        node[k] = 0;
      }
      for (std::size_t l = 0; l < depth; ++l) {
        for (std::size_t k = 0; k < lanes; ++k) {
          const T* p = &prefix_[(level_offset_[l] + node[k]) * kFanout];
          // Keep the mass below the node's total, so the child picked has a
          // non-zero total even where rounding made the mass reach it.
          const T m = mass[k] < p[kFanout - 1] ? mass[k] : below(p[kFanout - 1]);
          const std::size_t j = countAtMost(p, m);
          mass[k] = j == 0 ? m : m - p[j - 1];
          node[k] = node[k] * kFanout + j;
        }
      }
      for (std::size_t k = 0; k < lanes; ++k) out[first + k] = node[k];
    }
  }

 private:
  static constexpr T kUnset = std::numeric_limits<T>::has_infinity
                                  ? std::numeric_limits<T>::infinity()
                                  : std::numeric_limits<T>::max();
  struct Summary {
    T total = T(0);            // the node's last prefix sum
    T minimum = kUnset;        // over the node's leaves
    std::uint32_t argmin = 0;  // the first of its leaves of value `minimum`
  };
  struct Leaf {
    T value = T(0);          // 0 if never set
    T for_minimum = kUnset;  // the value, kUnset if never set
  };

  /// The largest T below x, for x > 0.
  static T below(T x) {
    if constexpr (std::is_floating_point_v<T>) {
      return std::nextafter(x, T(0));
    } else {
      return x - 1;
    }
  }

  /// How many of the node's kFanout prefix sums are <= m: the child whose
  /// range holds m, as they never decrease.
  static std::size_t countAtMost(const T* p, T m) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<T, double> && kFanout % 2 == 0) {
      // Each comparison lane is all ones (-1) where p <= m: add them up.
      const __m128d mm = _mm_set1_pd(m);
      __m128i negative_count = _mm_setzero_si128();
      for (std::size_t c = 0; c < kFanout; c += 2)
        negative_count =
            _mm_add_epi64(negative_count, _mm_castpd_si128(_mm_cmple_pd(_mm_load_pd(p + c), mm)));
      negative_count =
          _mm_add_epi64(negative_count, _mm_unpackhi_epi64(negative_count, negative_count));
      return static_cast<std::size_t>(-_mm_cvtsi128_si64(negative_count));
    }
#endif
    std::size_t j = 0;
    for (std::size_t c = 0; c < kFanout; ++c) j += p[c] <= m ? 1 : 0;
    return j;
  }

  void mark(std::uint32_t node, std::size_t level, std::uint32_t* list, std::size_t& count) {
    std::uint8_t& flag = dirty_[level_offset_[level] + node];
    if (flag) return;
    flag = 1;
    list[count++] = node;
  }

  void recomputeBottom(std::size_t node) {
    const std::size_t at = level_offset_[levels() - 1] + node;
    const Leaf* leaf = &leaf_[node * kFanout];
    T* p = &prefix_[at * kFanout];
    T sum = T(0), minimum = kUnset;
    std::size_t argmin = node * kFanout;
    for (std::size_t c = 0; c < kFanout; ++c) {
      sum += leaf[c].value;
      p[c] = sum;
      if (leaf[c].for_minimum < minimum) {
        minimum = leaf[c].for_minimum;
        argmin = node * kFanout + c;
      }
    }
    summary_[at] = Summary{sum, minimum, static_cast<std::uint32_t>(argmin)};
  }

  void recomputeInner(std::size_t level, std::size_t node) {
    const std::size_t at = level_offset_[level] + node;
    const std::size_t first_child = level_offset_[level + 1] + node * kFanout;
    T* p = &prefix_[at * kFanout];
    T sum = T(0), minimum = kUnset;
    const Summary* child = &summary_[first_child];
    std::uint32_t argmin = child[0].argmin;
    for (std::size_t c = 0; c < kFanout; ++c) {
      sum += child[c].total;
      p[c] = sum;
      if (child[c].minimum < minimum) {
        minimum = child[c].minimum;
        argmin = child[c].argmin;
      }
    }
    summary_[at] = Summary{sum, minimum, argmin};
  }

  std::size_t capacity_ = 0;
  std::vector<std::size_t> level_offset_{0};  // first node of each level; last = node count
  std::vector<T, replay::CacheLineAllocator<T>> prefix_;  // kFanout inclusive prefix sums per node
  std::vector<Summary> summary_;                          // per node, in the order of the nodes
  std::vector<Leaf> leaf_;
  std::vector<std::uint8_t> dirty_;               // per node: listed for recomputation
  std::vector<std::uint32_t> touched_, parents_;  // node ids of one level, two buffers
};

}  // namespace qplan::plugins
