// SPDX-License-Identifier: MIT
// tools/common/command_line.hpp: deprecated spellings are rewritten to the shared ones, and
// nothing else is.
#include "common/command_line.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace petmoco::test {
namespace {

using tools::CommandLine;
using tools::DeprecatedSpelling;

const std::vector<DeprecatedSpelling> kRenamed{{"--backend", "--firmware"},
                                               {"--port", "--board-port"}};

std::vector<std::string> rewritten(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  CommandLine cl(static_cast<int>(argv.size()), argv.data(), "tool", kRenamed);
  std::vector<std::string> result;
  for (int i = 0; i < cl.argc(); ++i) result.emplace_back(cl.argv()[i]);
  EXPECT_EQ(cl.argv()[cl.argc()], nullptr);
  return result;
}

TEST(CommandLine, RewritesEveryDeprecatedSpellingAndWarnsOnStderr) {
  testing::internal::CaptureStderr();
  const auto r = rewritten({"prog", "--backend", "rtl", "--port=7", "--seed", "3"});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(
      r, (std::vector<std::string>{"prog", "--firmware", "rtl", "--board-port=7", "--seed", "3"}));
  EXPECT_NE(err.find("tool: --backend is deprecated, use --firmware"), std::string::npos) << err;
  EXPECT_NE(err.find("tool: --port is deprecated, use --board-port"), std::string::npos) << err;
}

TEST(CommandLine, LeavesSharedSpellingsLookAlikesAndEverythingAfterDoubleDashAlone) {
  testing::internal::CaptureStderr();
  const std::vector<std::string> args{"--backend", "--firmware", "model", "--ports",
                                      "1",         "--backends", "--",    "--backend"};
  const auto r = rewritten(args);
  const std::string err = testing::internal::GetCapturedStderr();
  // argv[0] is never an option, even when it spells one.
  EXPECT_EQ(r, args);
  EXPECT_TRUE(err.empty()) << err;
}

}  // namespace
}  // namespace petmoco::test
