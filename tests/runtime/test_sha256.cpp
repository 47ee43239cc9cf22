// qplan::runtime::sha256Hex / sha256OfFile (the plugin files a run records):
// FIPS 180-4's test vectors, block boundaries, and a file against coreutils'
// sha256sum.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "qplan/errors.hpp"
#include "qplan/runtime/sha256.hpp"

namespace {

using qplan::runtime::sha256Hex;
using qplan::runtime::sha256OfFile;

TEST(Sha256, FipsVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, LengthsAroundTheBlockAndPaddingBoundaries) {
  // 55, 56 and 64 bytes: one block, the length spilling into a second, two blocks.
  EXPECT_EQ(sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256Hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Sha256, FileAgreesWithSha256sum) {
  const std::string path = ::testing::TempDir() + "/qplan_sha256_file.bin";
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>((i * 131) % 256);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(sha256OfFile(path), sha256Hex(bytes));
  std::FILE* pipe = popen(("sha256sum '" + path + "'").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[128] = {};
  ASSERT_NE(std::fgets(line, sizeof line, pipe), nullptr);
  pclose(pipe);
  EXPECT_EQ(std::string(line).substr(0, 64), sha256OfFile(path));
  std::remove(path.c_str());
}

TEST(Sha256, AFileThatCannotBeReadIsAnErrorNamingIt) {
  try {
    sha256OfFile("/nonexistent/qplan_plugin.so");
    FAIL() << "no error";
  } catch (const qplan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/qplan_plugin.so"), std::string::npos);
  }
}

}  // namespace
