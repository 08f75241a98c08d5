// SPDX-License-Identifier: MIT
// The tools' shipped inputs and their --data-dir option. Without --data-dir a file is found at
// run time by petmoco::requireDataFile (share/petmoco beside the program: installed or build
// tree, or $PETMOCO_DATA_DIR); with it, DIR is the only place looked in.
#pragma once

#include <unistd.h>

#include <string>

#include "petmoco/data_files.hpp"
#include "petmoco/error.hpp"

namespace petmoco::tools {

/// The shipped head trajectory under share/petmoco (the OpenSim treadmill trial, 60 Hz).
inline constexpr const char* kShippedTrajectory = "trajectories/opensim_walk1_treadmill_head.csv";

/// The help text of every tool's --data-dir option.
inline constexpr const char* kDataDirHelp =
    "Folder with the shipped files (trajectories/, geometry/, the plotting scripts), the only "
    "place looked in; default: $PETMOCO_DATA_DIR, then share/petmoco beside the program "
    "(installed: <prefix>/share/petmoco; build tree: build/share/petmoco)";

/// The path of the shipped file `relative`: `data_dir`/`relative` when `data_dir` is given, else
/// petmoco::requireDataFile(relative). @throws petmoco::ConfigError naming where it looked.
inline std::string shippedFile(const std::string& relative, const std::string& data_dir) {
  if (data_dir.empty()) return requireDataFile(relative);
  const std::string path = data_dir + "/" + relative;
  if (::access(path.c_str(), R_OK) != 0) {
    throw ConfigError("data file " + relative + " not found in " + data_dir + " (--data-dir)");
  }
  return path;
}

/// The shipped head trajectory's path.
inline std::string defaultTrajectoryPath(const std::string& data_dir = "") {
  return shippedFile(kShippedTrajectory, data_dir);
}

}  // namespace petmoco::tools
