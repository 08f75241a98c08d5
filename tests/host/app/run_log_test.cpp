// SPDX-License-Identifier: MIT
// The run logs' files: a file that cannot be written is refused when it is created (its header is
// flushed), a failed write or flush is reported, and close() says how many rows were written.
#include "petmoco/app/run_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::app {
namespace {

TEST(CsvFile, AnUnwritableFileIsRefusedWhenItIsCreated) {
  // /dev/full opens, and takes nothing: the header's flush fails at once, before any run.
  try {
    CsvFile f("/dev/full", "a,b");
    FAIL() << "/dev/full accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /dev/full"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvFile("/nonexistent-folder/x.csv", "a,b"), ConfigError);
}

TEST(CsvFile, RowsAreWrittenAndCountedAndCloseSucceeds) {
  const std::string path = ::testing::TempDir() + "/run_log_test.csv";
  {
    CsvFile f(path, "a,b");
    EXPECT_TRUE(f.row("%d,%d", 1, 2));
    EXPECT_TRUE(f.row("%d,%d", 3, 4));
    EXPECT_TRUE(f.flush());
    EXPECT_EQ(f.rows(), 2u);
    EXPECT_NO_THROW(f.close());
  }
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(all, "a,b\n1,2\n3,4\n");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace petmoco::app
