// core/grid/local_features.hpp: the dead-end lookahead over any step oracle,
// the egocentric visited-cell patch and the loop rule, without plugins.
#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

#include "qplan/grid/local_features.hpp"

using namespace qplan;
using namespace qplan::grid;

TEST(LocalFeatures, LookaheadCountsOracleCallsAndStopsAtTheGoal) {
  int calls = 0;
  const auto free_everywhere = [&](const GridPose&, int) {
    ++calls;
    return true;
  };
  // Depth-first, first branch succeeds: depth calls per action's continuation.
  EXPECT_TRUE(canContinue({0, 0, 0}, {50, 50}, 5, free_everywhere));
  EXPECT_EQ(calls, 5);
  const auto blocked = [](const GridPose&, int) { return false; };
  EXPECT_FALSE(canContinue({0, 0, 0}, {50, 50}, 1, blocked));
  EXPECT_TRUE(canContinue({0, 0, 0}, {50, 50}, 0, blocked));  // nothing to check
  EXPECT_TRUE(canContinue({3, 3, 0}, {3, 3}, 4, blocked));    // at the goal
}

TEST(LocalFeatures, DeadEndMaskMasksTheBranchWithoutContinuation) {
  // Only the forward step from the start is free, then nothing: forward is a
  // pocket; with depth 0 the mask is the one-step validity.
  const GridPose start{5, 5, 0};
  const auto only_first_forward = [&](const GridPose& p, int a) { return p == start && a == 1; };
  EXPECT_TRUE(deadEndFreeMask(start, {40, 40}, 1, only_first_forward).none());
  EXPECT_EQ(deadEndFreeMask(start, {40, 40}, 0, only_first_forward).word(0), 0b010u);
  // The pocket holds the goal: not a dead end.
  EXPECT_EQ(deadEndFreeMask(start, kinematicStep(start, 1).cell(), 3, only_first_forward).word(0),
            0b010u);
}

TEST(LocalFeatures, VisitedPatchIsEgocentric) {
  const std::set<std::pair<int, int>> visited{{6, 5}};  // the cell east of (5, 5)
  const auto seen = [&](int x, int y) { return visited.count({x, y}) != 0; };
  Eigen::VectorXd patch(visitedPatchSize(1));
  ASSERT_EQ(patch.size(), 8);
  // Facing east (heading 0): the visited cell is straight ahead, +u, v = 0:
  // row v = 0 (index 1 of 3), column u = +1 -> flat 5, minus the centre -> 4.
  writeVisitedPatch({5, 5, 0}, 1, seen, patch);
  EXPECT_EQ(patch.sum(), 1.0);
  EXPECT_EQ(patch(4), 1.0);
  // Facing north (heading 2), the same cell is on the robot's right: u = 0,
  // v = -1 -> flat 1.
  writeVisitedPatch({5, 5, 2}, 1, seen, patch);
  EXPECT_EQ(patch.sum(), 1.0);
  EXPECT_EQ(patch(1), 1.0);
  // The centre itself is never a feature.
  writeVisitedPatch({6, 5, 0}, 1, seen, patch);
  EXPECT_EQ(patch.sum(), 0.0);
}

TEST(LocalFeatures, AppendsNamedBoundedFeatures) {
  BoxSpace space;
  space.low = Eigen::VectorXd::Constant(2, -1.0);
  space.high = Eigen::VectorXd::Constant(2, 1.0);
  space.names = {"a", "b"};
  appendVisitedPatchFeatures(space, 2);
  ASSERT_EQ(space.dim(), 2 + 24);
  EXPECT_EQ(space.names.back(), "visited_patch_23");
  EXPECT_EQ(space.low(2), 0.0);
  EXPECT_EQ(space.high(25), 1.0);
}

TEST(LocalFeatures, LoopDetectorFollowsTheMemoryStamp) {
  LoopDetector loops;
  EXPECT_FALSE(loops.repeats({1, 1, 0}, 0));
  EXPECT_TRUE(loops.repeats({1, 1, 0}, 0));   // same pose, nothing new visited
  EXPECT_FALSE(loops.repeats({1, 1, 0}, 1));  // a new cell since: the state differs
  EXPECT_TRUE(loops.repeats({1, 1, 0}, 1));
  EXPECT_FALSE(loops.repeats({1, 1, 1}, 1));  // another heading is another pose
  loops.clear();
  EXPECT_FALSE(loops.repeats({1, 1, 0}, 1));
}

TEST(LocalFeatures, MaskBlockedStepsAsksAllowedActionsOnly) {
  std::vector<int> asked;
  const auto step_free = [&](const GridPose& p, int a) {
    EXPECT_EQ(p, (GridPose{2, 3, 4}));
    asked.push_back(a);
    return a != 1;
  };
  ActionMask mask = ActionMask::fromBits(5, 0b11011);
  maskBlockedSteps(mask, {2, 3, 4}, 5, step_free);
  EXPECT_EQ(mask, ActionMask::fromBits(5, 0b11001));
  EXPECT_EQ(asked, (std::vector<int>{0, 1, 3, 4}));
  // Only actions below action_count are asked and cleared.
  ActionMask wide = ActionMask::all(5);
  asked.clear();
  maskBlockedSteps(wide, {2, 3, 4}, 3, step_free);
  EXPECT_EQ(wide, ActionMask::fromBits(5, 0b11101));
  EXPECT_EQ(asked, (std::vector<int>{0, 1, 2}));
}
