// grid_env's action masks (docs/paper-mapping.md §9): the Table 1 rules
// table, the sensor rule, dead-end and motion-valid masks, as the library
// computes them and as grid_env applies them.
#include <gtest/gtest.h>

#include "grid_env_test_support.hpp"
#include "qplan/action_choice.hpp"

namespace qplan::plugins {
namespace {

// ---------------------------------------------------------------------------
// Masks
// ---------------------------------------------------------------------------

TEST(RulesTable, ShippedTable1) {
  const RulesTable t = RulesTable::load(kTable1);
  EXPECT_EQ(t.size(), 26u);
  // The row with lost marks: the rule gives {a1, a3}.
  EXPECT_EQ(t.allowed({0, 1, 0}), ActionMask::fromBits(3, 0b101));
  // A few rows read off the paper's table.
  EXPECT_EQ(t.allowed({1, 1, 0}), ActionMask::fromBits(3, 0b100));  // only a3
  EXPECT_EQ(t.allowed({1, 0, 1}), ActionMask::fromBits(3, 0b010));  // only a2
  EXPECT_EQ(t.allowed({0, 3, 1}), ActionMask::fromBits(3, 0b011));  // a1, a2
  // Unlisted readings allow all three, including (1,1,1) and readings without a 1.
  EXPECT_EQ(t.allowed({1, 1, 1}), ActionMask::all(3));
  EXPECT_EQ(t.allowed({0, 0, 0}), ActionMask::all(3));
  EXPECT_EQ(t.allowed({2, 3, 2}), ActionMask::all(3));
  // Every listed row follows the rule "an action whose sector reads 1 is not
  // allowed"; 37 readings contain a 1, so 11 of them are unlisted.
  int listed = 0, unlisted_with_one = 0;
  for (int l = 0; l < 4; ++l)
    for (int f = 0; f < 4; ++f)
      for (int r = 0; r < 4; ++r) {
        const std::array<int, 3> reading{l, f, r};
        const bool has_one = l == 1 || f == 1 || r == 1;
        const ActionMask m = t.allowed(reading);
        if (m != ActionMask::all(3)) {
          ++listed;
          EXPECT_TRUE(has_one);
          EXPECT_EQ(m, sensorRuleMask(reading)) << l << f << r;
        } else if (has_one) {
          ++unlisted_with_one;
        }
      }
  EXPECT_EQ(listed, 26);
  EXPECT_EQ(unlisted_with_one, 11);
}

TEST(RulesTable, SensorRuleMask) {
  EXPECT_EQ(sensorRuleMask({0, 0, 0}), ActionMask::all(3));
  EXPECT_EQ(sensorRuleMask({1, 2, 3}), ActionMask::fromBits(3, 0b110));
  EXPECT_EQ(sensorRuleMask({2, 1, 0}), ActionMask::fromBits(3, 0b101));
  EXPECT_EQ(sensorRuleMask({3, 3, 1}), ActionMask::fromBits(3, 0b011));
  EXPECT_TRUE(sensorRuleMask({1, 1, 1}).none());
}

void expectParseError(const std::string& text, const std::string& where) {
  try {
    RulesTable::parse(text, "rules.csv");
    ADD_FAILURE() << "no error, expected one at " << where;
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

TEST(RulesTable, ParseErrorsNameFileAndLine) {
  const std::string header = "D_UL,D_U,D_UR,a1,a2,a3\n";
  expectParseError("# comment\nD_UL,D_U,D_UR\n", "rules.csv:2:");           // bad header
  expectParseError(header + "0,1,0,1,0\n", "rules.csv:2:");                 // 5 fields
  expectParseError(header + "0,1,0,1,0,1,1\n", "rules.csv:2:");             // 7 fields
  expectParseError(header + "# c\n\n0,1,4,1,0,1\n", "rules.csv:4:");        // reading 4
  expectParseError(header + "0,1,0,1,0,1\n0,1,x,1,0,1\n", "rules.csv:3:");  // not a digit
  expectParseError(header + "0,1,0,1,0,2\n", "rules.csv:2:");               // mark 2
  expectParseError(header + "0,1,0,1,0,1\n0,1,0,1,0,1\n", "rules.csv:3:");  // duplicate
  expectParseError(header + "0,1,10,1,0,1\n", "rules.csv:2:");              // two digits
  expectParseError("# only a comment\n", "rules.csv: rules table is empty");
  // CRLF line endings are accepted.
  const RulesTable t = RulesTable::parse("D_UL,D_U,D_UR,a1,a2,a3\r\n1,0,0,0,1,1\r\n", "crlf");
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(t.allowed({1, 0, 0}), ActionMask::fromBits(3, 0b110));
  // A missing file is named.
  try {
    RulesTable::load("/nonexistent/dir/table.csv");
    ADD_FAILURE();
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/table.csv"), std::string::npos);
  }
}

TEST(MaskModesParse, ModesAndErrors) {
  EXPECT_FALSE(MaskModes::parse({"none"}).any());
  EXPECT_FALSE(MaskModes::parse({}).any());
  const MaskModes t = MaskModes::parse({"table1"});
  EXPECT_TRUE(t.table1 && !t.sensor_rule && !t.motion_valid);
  EXPECT_TRUE(t.needsReading());
  const MaskModes m = MaskModes::parse({"motion_valid"});
  EXPECT_TRUE(m.motion_valid && !m.table1 && !m.sensor_rule);
  EXPECT_FALSE(m.needsReading());
  const MaskModes all = MaskModes::parse({"table1", "sensor_rule", "motion_valid"});
  EXPECT_TRUE(all.table1 && all.sensor_rule && all.motion_valid);
  EXPECT_THROW(MaskModes::parse({"bogus"}), std::invalid_argument);
  EXPECT_THROW(MaskModes::parse({"table1", "bogus"}), std::invalid_argument);
  EXPECT_THROW(MaskModes::parse({"none", "table1"}), std::invalid_argument);
  EXPECT_THROW(MaskModes::parse({"sensor_rule", "none"}), std::invalid_argument);
}

// A pocket: from (3,2) heading N all three targets (2,3) (3,3) (4,3) are walls.
TEST(DeadEndMask, ForbidsSteppingIntoAPocketTheRobotCannotLeave) {
  GridMap map(7, 7);
  for (int x = 2; x <= 4; ++x) map.setOccupied(x, 3, true);
  const GridPose pose{3, 1, 2};  // heading N, the pocket ahead
  const GridCell far_goal{6, 6};
  // Forward reaches (3,2), which has no legal action; left/right stay open.
  EXPECT_EQ(deadEndFreeMask(map, pose, far_goal, CornerCutting::Allow, 1).word(0), 0b101u);
  EXPECT_EQ(motionValidMask(map, pose, CornerCutting::Allow).word(0), 0b111u);
  // The goal ends the episode, so a pocket holding the goal is no dead end.
  EXPECT_EQ(deadEndFreeMask(map, pose, GridCell{3, 2}, CornerCutting::Allow, 3).word(0), 0b111u);
  // Deeper lookahead sees further: from (3,0) heading N, forward is fine at
  // depth 1 (then turn away at (3,1)) and at depth 3 as well.
  EXPECT_TRUE(deadEndFreeMask(map, {3, 0, 2}, far_goal, CornerCutting::Allow, 3).allowed(1));
}

TEST(DeadEndMask, IsAConfigurableMaskMode) {
  const MaskModes m = MaskModes::parse({"sensor_rule", "dead_end"});
  EXPECT_TRUE(m.dead_end);
  EXPECT_TRUE(m.sensor_rule);
  Params p = cornerParams();
  p.applyOverride("mask=[sensor_rule,dead_end]");
  p.set("dead_end_lookahead", 2);
  auto env = makeEnv(p);
  const ResetResult r = env->reset(cornerSeed(*env), ResetOptions{});
  EXPECT_FALSE(r.mask.none());
  Params bad = cornerParams();
  bad.applyOverride("mask=dead_end");
  bad.set("dead_end_lookahead", 0);
  EXPECT_THROW(makeEnv(bad), ConfigError);
}

TEST(MotionValidMask, ForbidSeesTheUnobservableSideCell) {
  // (2,2) facing E with an obstacle directly to the left at (2,3): at 90°
  // from forward it lies in no sector, so the sensor reads (0,0,0) and
  // sensor_rule allows everything. Under forbid, a1 (NE to (3,3)) passes
  // (2,3) and collides: motion_valid removes it. Under allow nothing collides.
  GridMap map(5, 5);
  map.setOccupied(2, 3, true);
  EXPECT_EQ(motionValidMask(map, {2, 2, 0}, CornerCutting::Allow), ActionMask::all(3));
  EXPECT_EQ(motionValidMask(map, {2, 2, 0}, CornerCutting::Forbid), ActionMask::fromBits(3, 0b110));
  SectorSensor sensor;
  Params sp("s");
  sensor.configure(sp);
  grid::GridWorld world(map);
  Eigen::VectorXd raw(5);
  sensor.measure(world, grid::toWorld(map, {2, 2, 0}), map.cellCentre({4, 4}), raw);
  EXPECT_EQ(sensorRuleMask(
                {static_cast<int>(raw(0)), static_cast<int>(raw(1)), static_cast<int>(raw(2))}),
            ActionMask::all(3));
  // At the corner facing SW nothing is valid under either rule.
  EXPECT_TRUE(motionValidMask(map, {0, 0, 5}, CornerCutting::Allow).none());
}

// Walks random legal actions and hands every state's mask to `check`. With
// `mask_prevents_collisions`, a legal action must never collide.
void walkMasks(
    GridEnv& env, int episodes,
    const std::function<void(const GridEpisode&, const Eigen::VectorXd&, const ActionMask&)>& check,
    bool mask_prevents_collisions = true) {
  Rng rng(99);
  for (int ep = 0; ep < episodes; ++ep) {
    ResetResult r = env.reset(static_cast<std::uint64_t>(ep), ResetOptions{});
    Eigen::VectorXd obs = r.observation;
    ActionMask mask = r.mask;
    for (int t = 0; t < 80; ++t) {
      check(env.gridEpisode(), obs, mask);
      if (mask.none()) break;
      const int a = randomAllowedAction(mask, rng);
      const StepResult s = env.step(a);
      if (mask_prevents_collisions) {
        EXPECT_NE(s.outcome, Outcome::Collision) << "a legal action collided";
      }
      if (s.terminated || s.truncated) break;
      obs = s.observation;
      mask = s.mask;
    }
  }
}

TEST(GridEnvMasks, NoneAllowsEverything) {
  auto env = makeEnv(Params("env"));
  int states = 0;
  walkMasks(
      *env, 20,
      [&](const GridEpisode&, const Eigen::VectorXd&, const ActionMask& m) {
        EXPECT_EQ(m, ActionMask::all(3));
        ++states;
      },
      false);
  EXPECT_GT(states, 100);
}

TEST(GridEnvMasks, SensorRuleForbidsExactlyTheActionsReadingOne) {
  Params p("env");
  p.set("width", 9).set("height", 9).set("mask", "sensor_rule");
  auto env = makeEnv(p);
  int restricted = 0;
  walkMasks(*env, 40, [&](const GridEpisode& e, const Eigen::VectorXd& obs, const ActionMask& m) {
    const auto r = readings(obs);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(m.allowed(a), r[static_cast<std::size_t>(a)] != 1);
    // Under allow this is exactly the set of non-colliding actions.
    EXPECT_EQ(m, motionValidMask(e.map, e.poses.back(), CornerCutting::Allow));
    restricted += m != ActionMask::all(3);
  });
  EXPECT_GT(restricted, 20);  // the border was met often enough to mean something
}

TEST(GridEnvMasks, Table1MatchesTheTable) {
  Params p("env");
  p.set("width", 9).set("height", 9).set("mask", "table1").set("rules_file", kTable1);
  auto env = makeEnv(p);
  const RulesTable table = RulesTable::load(kTable1);
  int restricted = 0;
  walkMasks(
      *env, 40,
      [&](const GridEpisode&, const Eigen::VectorXd& obs, const ActionMask& m) {
        EXPECT_EQ(m, table.allowed(readings(obs)));
        restricted += m != ActionMask::all(3);
      },
      false);  // unlisted readings such as (1,1,1) allow colliding actions
  EXPECT_GT(restricted, 20);
}

TEST(GridEnvMasks, Table1HandWorkedState) {
  // At (1,0) facing E (corner task after a3) the reading is (0,3,1): Table 1
  // row "0,3,1,1,1,0" allows a1 and a2.
  Params p = cornerParams();
  p.set("mask", "table1");
  auto env = makeEnv(p);
  const ResetResult r = env->reset(cornerSeed(*env), ResetOptions{});
  EXPECT_EQ(r.mask, ActionMask::all(3));  // reading (3,0,3) is not in the table
  const StepResult s = env->step(2);
  EXPECT_EQ(readings(s.observation), (std::array<int, 3>{0, 3, 1}));
  EXPECT_EQ(s.mask, ActionMask::fromBits(3, 0b011));
}

TEST(GridEnvMasks, MotionValidUnderForbidIsTheNonCollidingSet) {
  Params p("env");
  p.set("width", 9).set("height", 9).set("corner_cutting", "forbid").set("mask", "motion_valid");
  auto env = makeEnv(p);
  int restricted = 0;
  walkMasks(*env, 40, [&](const GridEpisode& e, const Eigen::VectorXd&, const ActionMask& m) {
    EXPECT_EQ(e.corner_cutting, CornerCutting::Forbid);
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(m.allowed(a), !grid::stepCollides(e.map, e.poses.back(), a, CornerCutting::Forbid));
    restricted += m != ActionMask::all(3);
  });
  EXPECT_GT(restricted, 20);
}

TEST(GridEnvMasks, ListOfModesIsTheirIntersection) {
  Params p("env");
  p.set("width", 9).set("height", 9);
  p.set("mask", std::vector<std::string>{"table1", "sensor_rule", "motion_valid"});
  auto env = makeEnv(p);
  const RulesTable table = RulesTable::load(kTable1);
  walkMasks(*env, 30, [&](const GridEpisode& e, const Eigen::VectorXd& obs, const ActionMask& m) {
    const auto r = readings(obs);
    EXPECT_EQ(m, table.allowed(r) & sensorRuleMask(r) &
                     motionValidMask(e.map, e.poses.back(), CornerCutting::Allow));
  });
}

}  // namespace
}  // namespace qplan::plugins
