// qplan/action_choice.hpp: the greedy and the random choice among the actions
// a mask allows, the rules every discrete policy and the trainer share.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "qplan/action_choice.hpp"

using namespace qplan;

namespace {
int argmaxOf(const std::vector<double>& values, const ActionMask& mask) {
  return maskedArgmax(mask, static_cast<int>(values.size()),
                      [&](int a) { return values[static_cast<std::size_t>(a)]; });
}
}  // namespace

TEST(MaskedArgmax, HighestAllowedValue) {
  EXPECT_EQ(argmaxOf({1.0, 5.0, 3.0}, ActionMask::all(3)), 1);
  EXPECT_EQ(argmaxOf({1.0, 5.0, 3.0}, ActionMask::fromBits(3, 0b101)), 2);
  EXPECT_EQ(argmaxOf({-4.0, -2.0, -3.0}, ActionMask::fromBits(3, 0b101)), 2);
  EXPECT_EQ(argmaxOf({1.0, 5.0, 3.0}, ActionMask::fromBits(3, 0b001)), 0);
}

TEST(MaskedArgmax, TiesGoToTheLowestAllowedIndex) {
  EXPECT_EQ(argmaxOf({2.0, 2.0, 2.0}, ActionMask::all(3)), 0);
  EXPECT_EQ(argmaxOf({2.0, 2.0, 2.0}, ActionMask::fromBits(3, 0b110)), 1);
  EXPECT_EQ(argmaxOf({1.0, 7.0, 7.0, 7.0}, ActionMask::fromBits(4, 0b1101)), 2);
  // -0.0 == 0.0: a tie, not a larger value.
  EXPECT_EQ(argmaxOf({-0.0, 0.0}, ActionMask::all(2)), 0);
}

TEST(MaskedArgmax, AllMaskedIsMinusOne) {
  EXPECT_EQ(argmaxOf({1.0, 2.0, 3.0}, ActionMask::fromBits(3, 0)), -1);
  // Only actions 0..n-1 count: a mask wider than the values allows none of them.
  EXPECT_EQ(argmaxOf({1.0, 2.0}, ActionMask::fromBits(4, 0b1100)), -1);
  EXPECT_EQ(argmaxOf({}, ActionMask::all(3)), -1);
}

TEST(MaskedArgmax, NaNNeverBeatsAnEarlierValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(argmaxOf({1.0, nan, 0.5}, ActionMask::all(3)), 0);
  // A NaN first stays the choice: nothing compares greater than it.
  EXPECT_EQ(argmaxOf({nan, 9.0}, ActionMask::all(2)), 0);
  EXPECT_EQ(argmaxOf({nan, 9.0}, ActionMask::fromBits(2, 0b10)), 1);
}

TEST(MaskedArgmax, AsksOnlyAllowedActionsOnceEach) {
  std::vector<int> asked;
  const int best = maskedArgmax(ActionMask::fromBits(5, 0b10110), 5, [&](int a) {
    asked.push_back(a);
    return static_cast<float>(-a);
  });
  EXPECT_EQ(best, 1);
  EXPECT_EQ(asked, (std::vector<int>{1, 2, 4}));
}

TEST(RandomAllowedAction, UniformOverTheAllowedOnesWithOneDraw) {
  const ActionMask mask = ActionMask::fromBits(5, 0b10110);
  Rng rng(7), same(7);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 30000; ++i) {
    const int a = randomAllowedAction(mask, rng);
    ASSERT_TRUE(mask.allowed(a)) << a;
    // Exactly one uniformIndex(count) draw: the k-th allowed action.
    EXPECT_EQ(a, mask.nth(static_cast<int>(same.uniformIndex(3))));
    ++counts[static_cast<std::size_t>(a)];
  }
  for (int a : {1, 2, 4}) EXPECT_NEAR(counts[static_cast<std::size_t>(a)], 10000, 400) << a;
  EXPECT_EQ(randomAllowedAction(ActionMask::fromBits(3, 0b100), rng), 2);
}

// Masks wider than one 64-bit word: CrowdNav's 81 actions and the 256 limit.
TEST(ActionMask, AllAndFromWordsCoverEveryWordUpToTheSize) {
  for (int n : {0, 1, 63, 64, 65, 81, 128, 129, 255, 256}) {
    const ActionMask all = ActionMask::all(n);
    EXPECT_EQ(all.size(), n);
    EXPECT_EQ(all.count(), n) << n;
    EXPECT_EQ(all.none(), n == 0);
    for (int a = -1; a <= n; ++a) EXPECT_EQ(all.allowed(a), a >= 0 && a < n) << n << " " << a;
    ActionMask::Words ones;
    ones.fill(~0ULL);
    EXPECT_EQ(ActionMask::fromWords(n, ones), all) << "bits at or above the size are dropped";
  }
}

TEST(ActionMask, SetNthAndAndAcrossWords) {
  ActionMask m = ActionMask::fromBits(81, 0);
  for (int a : {3, 63, 64, 80}) m.set(a, true);
  EXPECT_EQ(m.count(), 4);
  EXPECT_EQ(m.word(0), (1ULL << 3) | (1ULL << 63));
  EXPECT_EQ(m.word(1), (1ULL << 0) | (1ULL << 16));
  EXPECT_EQ(m.nth(0), 3);
  EXPECT_EQ(m.nth(1), 63);
  EXPECT_EQ(m.nth(2), 64);
  EXPECT_EQ(m.nth(3), 80);
  m.set(63, false);
  EXPECT_FALSE(m.allowed(63));
  EXPECT_EQ(m.nth(1), 64);
  ActionMask high = ActionMask::fromBits(81, 0);
  high.set(80, true);
  EXPECT_EQ(m & high, high);
  EXPECT_NE(m, high);
  EXPECT_NE(ActionMask::fromBits(81, 1), ActionMask::fromBits(82, 1)) << "sizes differ";
}

TEST(ActionMask, ChoicesReachActionsBeyondTheFirstWord) {
  ActionMask m = ActionMask::fromBits(81, 0b1);
  m.set(77, true);
  std::vector<double> values(81, 0.0);
  values[77] = 1.0;
  EXPECT_EQ(argmaxOf(values, m), 77);
  Rng rng(3);
  std::vector<int> counts(81, 0);
  for (int i = 0; i < 2000; ++i) ++counts[static_cast<std::size_t>(randomAllowedAction(m, rng))];
  EXPECT_EQ(counts[0] + counts[77], 2000);
  EXPECT_NEAR(counts[77], 1000, 150);
}

TEST(ActionMask, ActionsOutsideTheSizeAreNeverSetAndSizesAreClamped) {
  ActionMask m = ActionMask::fromBits(81, 0);
  for (int a : {-1, 81, 255, 256, 1000}) m.set(a, true);
  EXPECT_TRUE(m.none());
  EXPECT_EQ(m, ActionMask::fromBits(81, 0));
  EXPECT_EQ(ActionMask::all(300).size(), ActionMask::kMaxActions);
  EXPECT_FALSE(ActionMask::all(300).allowed(256));
  EXPECT_EQ(ActionMask::all(-3).size(), 0);
}
