// SPDX-License-Identifier: MIT
// Shipped data files are found through PETMOCO_DATA_DIR, else in the build tree's share/petmoco
// above the executable; a missing one is an empty path, or an error naming every place searched.
#include "petmoco/data_files.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Sets or clears PETMOCO_DATA_DIR for one test and restores it after.
class DataDirVariable {
 public:
  explicit DataDirVariable(const char* value) {
    if (const char* old = std::getenv("PETMOCO_DATA_DIR")) {
      old_ = old;
      had_ = true;
    }
    if (value != nullptr) {
      ::setenv("PETMOCO_DATA_DIR", value, 1);
    } else {
      ::unsetenv("PETMOCO_DATA_DIR");
    }
  }
  ~DataDirVariable() {
    if (had_) {
      ::setenv("PETMOCO_DATA_DIR", old_.c_str(), 1);
    } else {
      ::unsetenv("PETMOCO_DATA_DIR");
    }
  }

 private:
  std::string old_;
  bool had_ = false;
};

TEST(DataFiles, TheBuildTreeCopyIsFoundAboveTheExecutable) {
  const DataDirVariable unset(nullptr);
  const std::string path = findDataFile("geometry/proposed_6_6.cfg");
  EXPECT_EQ(path.rfind(PETMOCO_BINARY_DIR "/", 0), 0u) << path;
  EXPECT_NE(path.find("/share/petmoco/geometry/proposed_6_6.cfg"), std::string::npos) << path;
  EXPECT_EQ(slurp(path), slurp(PETMOCO_SOURCE_DIR "/data/geometry/proposed_6_6.cfg"));
}

TEST(DataFiles, TheVariableComesFirst) {
  const std::filesystem::path dir =
      std::filesystem::path(PETMOCO_TEST_OUTPUT_DIR) / "data_dir_variable" / "geometry";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "proposed_6_6.cfg") << "# not the shipped geometry\n"; }
  const DataDirVariable set(dir.parent_path().c_str());
  EXPECT_EQ(findDataFile("geometry/proposed_6_6.cfg"), (dir / "proposed_6_6.cfg").string());
}

TEST(DataFiles, AVariableWithoutTheFileFallsThroughToTheBuildCopy) {
  const DataDirVariable set(PETMOCO_TEST_OUTPUT_DIR "/no_such_folder");
  const std::string path = findDataFile("trajectories/opensim_walk1_treadmill_head.csv");
  EXPECT_EQ(path.rfind(PETMOCO_BINARY_DIR "/", 0), 0u) << path;
}

TEST(DataFiles, AMissingFileIsEmptyAndRequireNamesWhereItLooked) {
  const DataDirVariable set("/nonexistent-petmoco-data");
  EXPECT_EQ(findDataFile("geometry/no_such_file.cfg"), "");
  try {
    requireDataFile("geometry/no_such_file.cfg");
    FAIL() << "requireDataFile did not throw";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("geometry/no_such_file.cfg"), std::string::npos) << what;
    EXPECT_NE(what.find("PETMOCO_DATA_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find("/nonexistent-petmoco-data/geometry/no_such_file.cfg"), std::string::npos)
        << what;
    EXPECT_NE(what.find("/share/petmoco/geometry/no_such_file.cfg"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace petmoco
