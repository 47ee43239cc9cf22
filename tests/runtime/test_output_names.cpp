// qplan/runtime/output_names.hpp: the one name rule every name from a config
// or a record follows before it becomes part of a path (docs/reliability.md,
// "Names are not paths").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "qplan/runtime/output_names.hpp"

namespace {

using namespace qplan;

TEST(OutputNames, TheRuleAcceptsFileNamesAndRefusesPathsSeparatorsAndLongNames) {
  for (const std::string& good :
       std::vector<std::string>{"dense-21x21", "room-32-32-4", "GridAStar", "a.b_c+d-e", "x", "..a",
                                std::string(100, 'n')})
    EXPECT_EQ(runtime::outputNameProblem(good), "") << good;
  for (const std::string& bad :
       std::vector<std::string>{"", ".", "..", "../x", "a/b", "a,b", "a b", "a\nb", "a:b", "a*",
                                "$HOME", std::string(101, 'n'), std::string(300, 'n')})
    EXPECT_NE(runtime::outputNameProblem(bad), "") << bad;
  EXPECT_NE(runtime::outputNameProblem("a/b").find("'/'"), std::string::npos);
  EXPECT_NE(runtime::outputNameProblem(std::string(300, 'n')).find("300 characters"),
            std::string::npos);
  EXPECT_NE(runtime::outputNameProblem(std::string("a\0b", 3)).find("0x00"), std::string::npos);
}

}  // namespace
