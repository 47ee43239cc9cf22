#pragma once
#include <cstdint>

namespace qplan {

/// Set of legal actions among `size()` discrete actions (at most 64).
/// A value type: cheap to copy, no allocation.
class ActionMask {
 public:
  static constexpr int kMaxActions = 64;

  ActionMask() = default;
  /// All `n` actions allowed.
  static ActionMask all(int n) {
    ActionMask m;
    m.size_ = n;
    m.bits_ = n >= 64 ? ~0ULL : ((1ULL << n) - 1ULL);
    return m;
  }
  static ActionMask fromBits(int n, std::uint64_t bits) {
    ActionMask m = all(n);
    m.bits_ &= bits;
    return m;
  }

  int size() const { return size_; }
  std::uint64_t bits() const { return bits_; }
  bool allowed(int action) const {
    return action >= 0 && action < size_ && ((bits_ >> action) & 1ULL);
  }
  void set(int action, bool allow) {
    if (allow)
      bits_ |= (1ULL << action);
    else
      bits_ &= ~(1ULL << action);
  }
  int count() const { return __builtin_popcountll(bits_); }
  bool none() const { return bits_ == 0; }
  /// The k-th allowed action (0-based), k < count().
  int nth(int k) const {
    std::uint64_t b = bits_;
    for (int i = 0; i < k; ++i) b &= b - 1;
    return __builtin_ctzll(b);
  }
  ActionMask operator&(const ActionMask& o) const { return fromBits(size_, bits_ & o.bits_); }
  bool operator==(const ActionMask& o) const { return size_ == o.size_ && bits_ == o.bits_; }
  bool operator!=(const ActionMask& o) const { return !(*this == o); }

 private:
  int size_ = 0;
  std::uint64_t bits_ = 0;
};

}  // namespace qplan
