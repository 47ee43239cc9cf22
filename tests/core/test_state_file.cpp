// Rng state and qplan/state_file.hpp: the bit-exact building blocks of checkpoints.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <cstring>
#include <filesystem>
#include <limits>

#include "qplan/errors.hpp"
#include "qplan/rng.hpp"
#include "qplan/state_file.hpp"

namespace {

using namespace qplan;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("qplan_state_file_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(RngState, SetStateContinuesTheSameSequence) {
  Rng a(42);
  for (int i = 0; i < 17; ++i) a.nextU64();
  Rng b(7);
  b.setState(a.state());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.nextU64(), b.nextU64()) << i;
}

TEST(RngState, AllZeroStateIsRefused) {
  Rng r(1);
  EXPECT_THROW(r.setState({0, 0, 0, 0}), std::invalid_argument);
}

TEST(StateFile, RoundTripsEveryValueBitForBit) {
  const std::string path = tempPath("round_trip");
  Rng rng(5);
  rng.nextU64();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<double> values{0.1, -0.0, tiny, 1e308, 1.0 / 3.0};
  StateWriter w("some_plugin");
  w.putInt("negative", -123456789012345LL);
  w.putUint("big", 0xFFFFFFFFFFFFFFFFULL);
  w.putDouble("third", 1.0 / 3.0);
  w.putString("text", "a b c");
  w.putRng("rng", rng);
  w.putArray("values", values.data(), values.size());
  w.write(path);

  const StateReader r(path, "some_plugin");
  EXPECT_EQ(r.getInt("negative"), -123456789012345LL);
  EXPECT_EQ(r.getUint("big"), 0xFFFFFFFFFFFFFFFFULL);
  EXPECT_EQ(r.getDouble("third"), 1.0 / 3.0);
  EXPECT_EQ(r.getString("text"), "a b c");
  Rng back(0);
  r.getRng("rng", back);
  EXPECT_EQ(back.nextU64(), rng.nextU64());
  const auto got = r.getArray("values", values.size());
  ASSERT_EQ(got.size(), values.size());
  EXPECT_EQ(std::memcmp(got.data(), values.data(), values.size() * sizeof(double)), 0);
  std::filesystem::remove(path);
}

TEST(StateFile, DefectsNameTheFileAndTheKey) {
  const std::string path = tempPath("defects");
  StateWriter w("some_plugin");
  const double one = 1.0;
  w.putArray("values", &one, 1);
  w.write(path);
  try {
    StateReader(path, "other_plugin");
    ADD_FAILURE() << "another plugin's state file was accepted";
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  const StateReader r(path, "some_plugin");
  try {
    r.getArray("values", 2);
    ADD_FAILURE() << "an array of the wrong size was accepted";
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("'values' has 1 values"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.getInt("missing"), FileFormatError);
  std::filesystem::remove(path);
}

}  // namespace
