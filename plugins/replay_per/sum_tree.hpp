#pragma once
// A complete binary tree over `capacity` leaves that keeps, for every node,
// the sum and the minimum of its leaves: O(log n) update, prefix-sum search
// and total. Knows nothing of replay or plugins.
//
// Leaves are padded to a power of two; the padding leaves hold 0 (sum) and
// "no value" (minimum), so a capacity that is not a power of two behaves like
// one whose extra leaves were never set.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace qplan::plugins {

template <class T>
class SumTree {
  static_assert(std::is_arithmetic_v<T>, "SumTree<T>: T must be an arithmetic type");

 public:
  SumTree() = default;
  explicit SumTree(std::size_t capacity) { reset(capacity); }

  void reset(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SumTree: capacity must be positive");
    leaves_ = 1;
    while (leaves_ < capacity) leaves_ *= 2;
    capacity_ = capacity;
    sum_.assign(2 * leaves_, T(0));
    min_.assign(2 * leaves_, kUnset);
  }

  std::size_t capacity() const { return capacity_; }
  T total() const { return sum_[1]; }
  /// Minimum over leaves that were ever set (infinity, or the largest T for
  /// types without an infinity, if none was).
  T minimum() const { return min_[1]; }
  /// Leaf i (0 if never set).
  T get(std::size_t i) const {
    if (i >= capacity_) throw std::out_of_range("SumTree::get: index out of range");
    return sum_[leaves_ + i];
  }

  /// Sets leaf i to `value` (>= 0; NaN is rejected).
  void set(std::size_t i, T value) {
    if (i >= capacity_) throw std::out_of_range("SumTree::set: index out of range");
    if (!(value >= T(0))) throw std::invalid_argument("SumTree::set: negative priority");
    std::size_t node = leaves_ + i;
    sum_[node] = value;
    min_[node] = value;
    for (node /= 2; node >= 1; node /= 2) {
      sum_[node] = sum_[2 * node] + sum_[2 * node + 1];
      min_[node] = std::min(min_[2 * node], min_[2 * node + 1]);
    }
  }

  /// The leaf i with prefix(i) <= mass < prefix(i) + get(i), for mass in
  /// [0, total()). Leaves of zero value are never returned while total() > 0
  /// (rounding in the partial sums can only move the answer to a nearby
  /// non-zero leaf). O(log capacity).
  std::size_t find(T mass) const {
    std::size_t node = 1;
    while (node < leaves_) {
      const T left = sum_[2 * node];
      if (mass < left || sum_[2 * node + 1] <= T(0)) {
        node = 2 * node;
      } else {
        mass -= left;
        node = 2 * node + 1;
      }
    }
    return std::min(node - leaves_, capacity_ - 1);
  }

 private:
  static constexpr T kUnset = std::numeric_limits<T>::has_infinity
                                  ? std::numeric_limits<T>::infinity()
                                  : std::numeric_limits<T>::max();

  std::size_t capacity_ = 0;
  std::size_t leaves_ = 0;
  std::vector<T> sum_;
  std::vector<T> min_;
};

}  // namespace qplan::plugins
