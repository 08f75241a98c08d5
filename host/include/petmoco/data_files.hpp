// SPDX-License-Identifier: MIT
// Where the files the project ships (data/ in the source tree, share/petmoco/ when installed) are
// found at run time, without a path baked in at build time.
#pragma once

#include <string>

namespace petmoco {

/// The path of the shipped data file `relative` (as under data/, e.g.
/// "geometry/proposed_6_6.cfg"), found in this order:
///   1. `$PETMOCO_DATA_DIR/<relative>`, when the environment variable is set;
///   2. `<dir>/share/petmoco/<relative>` for `dir` = the running executable's folder and up to
///      four of its parents: an install (`bin/..`) and the build tree, where the build puts a
///      copy of data/ into `build/share/petmoco`.
/// Returns the first readable one, or an empty string when none is.
std::string findDataFile(const std::string& relative);

/// The same, but throws petmoco::ConfigError naming `relative` and every place searched when the
/// file is in none of them. @throws petmoco::ConfigError
std::string requireDataFile(const std::string& relative);

}  // namespace petmoco
