// SPDX-License-Identifier: MIT
// petmoco-ur: one decoded RobotState as a single JSON line.
#pragma once

#include <string>

#include "petmoco/ur/connection.hpp"

namespace petmoco::urtool {

/// {"time":..,"version":"3.14","size":1140,...}; fields the version lacks are null; non-finite
/// numbers are null (JSON has no NaN).
std::string stateJson(const ur::RobotState& state, const ur::ConnectionStats& stats);

}  // namespace petmoco::urtool
