// SPDX-License-Identifier: MIT
// Where the tools find the shipped data (data/ in the source tree, else the installation's
// share/petmoco): the compile definitions PETMOCO_TOOLS_DATA_DIR and
// PETMOCO_TOOLS_INSTALLED_DATA_DIR give the two places.
#pragma once

#include <unistd.h>

#include <string>

namespace petmoco::tools {

/// data/<relative> from the source tree if it is there, else from the installation.
inline std::string dataPath(const std::string& relative) {
  const std::string source = std::string(PETMOCO_TOOLS_DATA_DIR) + "/" + relative;
  if (access(source.c_str(), R_OK) == 0) return source;
  return std::string(PETMOCO_TOOLS_INSTALLED_DATA_DIR) + "/" + relative;
}

/// The shipped head trajectory (the OpenSim treadmill trial, 60 Hz).
inline std::string defaultTrajectoryPath() {
  return dataPath("trajectories/opensim_walk1_treadmill_head.csv");
}

}  // namespace petmoco::tools
