// SPDX-License-Identifier: MIT
// Small text helpers shared by the motion readers (internal).
#pragma once

#include <string>
#include <vector>

namespace petmoco::motion::detail {

/// Splits on `sep`, keeping empty fields; strips a trailing '\r' from the line first.
std::vector<std::string> split(std::string line, char sep);
/// Removes leading and trailing blanks (space, tab, CR).
std::string trim(const std::string& s);
/// Parses a finite-or-NaN double; empty or "nan" gives NaN. Returns false if `s` is not a number.
bool parseNumber(const std::string& s, double& out);
/// Snaps a rate to the nearest integer Hz when within 0.1 %.
double snapRate(double rate_hz);

}  // namespace petmoco::motion::detail
