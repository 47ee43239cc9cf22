// qplan/file_io.hpp's output promises (docs/reliability.md, "Outputs never
// follow a planted link"), for every writer: core's and the runtime's episode
// dump. The name rule of qplan/runtime/output_names.hpp:
// tests/runtime/test_output_names.cpp.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace qplan;

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "out");
    outside_ = (dir_ / "outside.txt").string();
    std::ofstream(outside_) << "precious\n";
  }
  std::string read(const std::string& path) const {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string out(const std::string& name) const { return (dir_ / "out" / name).string(); }
  const TempDir tmp_{"qplan_file_io"};
  const fs::path dir_ = tmp_.path();
  std::string outside_;
};

TEST_F(OutputFiles, APartialNamePlantedAsALinkIsRefusedAndItsTargetKept) {
  const std::string path = out("results.csv");
  fs::create_symlink(outside_, path + ".partial");
  try {
    writeFileAtomically(path, "a,b\n");
    FAIL() << "wrote through a planted link";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".partial is a symbolic link"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read(outside_), "precious\n");
  EXPECT_FALSE(fs::exists(path));
  // A dangling link (to a file that would be created) is refused the same way.
  const std::string other = out("path.json");
  fs::create_symlink((dir_ / "created-outside").string(), other + ".partial");
  EXPECT_THROW(writeFileAtomically(other, "{}\n"), Error);
  EXPECT_FALSE(fs::exists(dir_ / "created-outside"));
}

TEST_F(OutputFiles, EveryWriterRefusesALinkUnderItsPartialName) {
  for (const std::string& name :
       std::vector<std::string>{"log.txt", "episodes.jsonl", "episodes.jsonl.gz"}) {
    const std::string path = out(name);
    fs::create_symlink(outside_, path + ".partial");
    if (name == "log.txt") {
      EXPECT_THROW(AtomicOutputFile file(path), Error) << name;
    } else {
      EXPECT_THROW(runtime::EpisodeDumpFile dump(path), Error) << name;
    }
    EXPECT_EQ(read(outside_), "precious\n") << name;
    EXPECT_TRUE(fs::is_symlink(path + ".partial")) << "the link itself stays, for its owner";
  }
}

TEST_F(OutputFiles, AFifoUnderThePartialNameIsRefusedWithoutBlocking) {
  const std::string path = out("summary.json");
  ASSERT_EQ(::mkfifo((path + ".partial").c_str(), 0600), 0);
  try {
    writeFileAtomically(path, "{}\n");
    FAIL() << "opened a FIFO";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a FIFO"), std::string::npos) << e.what();
  }
}

TEST_F(OutputFiles, ARegularPartialFileLeftByAKilledRunIsReplaced) {
  const std::string path = out("weights.qpw");
  std::ofstream(path + ".partial") << "half a file";
  // A hard link elsewhere to that leftover keeps its content: only the name goes.
  fs::create_hard_link(path + ".partial", dir_ / "hard");
  writeFileAtomically(path, "complete\n");
  EXPECT_EQ(read(path), "complete\n");
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(read((dir_ / "hard").string()), "half a file");
}

TEST_F(OutputFiles, ALinkUnderTheFinalNameIsReplacedNotFollowed) {
  const std::string path = out("config.yaml");
  fs::create_symlink(outside_, path);
  writeFileAtomically(path, "seed: 1\n");
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(read(path), "seed: 1\n");
  EXPECT_EQ(read(outside_), "precious\n");
}

TEST_F(OutputFiles, WritersProduceTheBytesGiven) {
  std::string big(300000, 'x');
  for (std::size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>('a' + i % 26);
  writeFileAtomically(out("big"), big);
  EXPECT_EQ(read(out("big")), big);
  {
    AtomicOutputFile file(out("streamed"));
    for (int i = 0; i < 20000; ++i) file.stream() << i << '\n';
    file.commit();
  }
  std::string expected;
  for (int i = 0; i < 20000; ++i) expected += std::to_string(i) + "\n";
  EXPECT_EQ(read(out("streamed")), expected);
  {
    AtomicOutputFile dropped(out("dropped"));
    dropped.stream() << "never committed";
  }
  EXPECT_FALSE(fs::exists(out("dropped")));
  EXPECT_FALSE(fs::exists(out("dropped.partial")));
}

}  // namespace
