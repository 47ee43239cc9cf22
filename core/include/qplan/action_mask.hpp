#pragma once
#include <array>
#include <cstdint>

namespace qplan {

/// Set of legal actions among `size()` discrete actions, at most kMaxActions
/// (256: CrowdNav's 81 and finer crowd action sets fit; the grid worlds use 3
/// to 8). A value type of fixed size: cheap to copy, no allocation.
/// Sizes are clamped to [0, kMaxActions] (qplan refuses an environment with
/// more actions at load); allowed() is false and set() does nothing for an
/// action outside [0, size()). Bits at and above size() are always clear, so
/// == compares only the set.
class ActionMask {
 public:
  static constexpr int kMaxActions = 256;
  /// 64-bit words of the set: action a is bit a % 64 of word(a / 64).
  static constexpr int kWords = kMaxActions / 64;
  using Words = std::array<std::uint64_t, kWords>;

  ActionMask() = default;
  /// All `n` actions allowed.
  static ActionMask all(int n) {
    ActionMask m;
    n = n < 0 ? 0 : n > kMaxActions ? kMaxActions : n;
    m.size_ = n;
    for (int w = 0; w < kWords; ++w) {
      const int in_word = n - 64 * w;
      m.words_[w] = in_word >= 64 ? ~0ULL : in_word <= 0 ? 0ULL : ((1ULL << in_word) - 1ULL);
    }
    return m;
  }
  /// Actions 0..63 from `bits` (bit a allows action a), none above 63.
  static ActionMask fromBits(int n, std::uint64_t bits) {
    Words words{};
    words[0] = bits;
    return fromWords(n, words);
  }
  /// The whole set from its words (see word()); bits at or above n are dropped.
  static ActionMask fromWords(int n, const Words& words) {
    ActionMask m = all(n);
    for (int w = 0; w < kWords; ++w) m.words_[w] &= words[w];
    return m;
  }

  int size() const { return size_; }
  /// Word `w` (0 <= w < kWords): actions 64w .. 64w+63, bit a % 64 for action a.
  std::uint64_t word(int w) const { return words_[w]; }
  const Words& words() const { return words_; }
  bool allowed(int action) const {
    return action >= 0 && action < size_ && ((words_[action >> 6] >> (action & 63)) & 1ULL);
  }
  void set(int action, bool allow) {
    if (action < 0 || action >= size_) return;
    const std::uint64_t bit = 1ULL << (action & 63);
    if (allow)
      words_[action >> 6] |= bit;
    else
      words_[action >> 6] &= ~bit;
  }
  int count() const {
    int c = 0;
    for (std::uint64_t w : words_) c += __builtin_popcountll(w);
    return c;
  }
  bool none() const {
    std::uint64_t any = 0;
    for (std::uint64_t w : words_) any |= w;
    return any == 0;
  }
  /// The k-th allowed action (0-based), k < count().
  int nth(int k) const {
    for (int w = 0; w < kWords; ++w) {
      std::uint64_t b = words_[w];
      const int here = __builtin_popcountll(b);
      if (k >= here) {
        k -= here;
        continue;
      }
      for (int i = 0; i < k; ++i) b &= b - 1;
      return 64 * w + __builtin_ctzll(b);
    }
    return -1;  // k >= count(): outside the precondition
  }
  ActionMask operator&(const ActionMask& o) const {
    ActionMask m = *this;
    for (int w = 0; w < kWords; ++w) m.words_[w] &= o.words_[w];
    return m;
  }
  bool operator==(const ActionMask& o) const { return size_ == o.size_ && words_ == o.words_; }
  bool operator!=(const ActionMask& o) const { return !(*this == o); }

 private:
  int size_ = 0;
  Words words_{};
};

}  // namespace qplan
