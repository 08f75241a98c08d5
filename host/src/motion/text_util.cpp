// SPDX-License-Identifier: MIT
// Small text helpers shared by the motion readers.
#include "text_util.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace petmoco::motion::detail {

std::vector<std::string> split(std::string line, char sep) {
  if (!line.empty() && line.back() == '\r') {
    line.pop_back();
  }
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(sep, start);
    if (at == std::string::npos) {
      out.push_back(line.substr(start));
      break;
    }
    out.push_back(line.substr(start, at - start));
    start = at + 1;
  }
  return out;
}

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) {
    ++b;
  }
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) {
    --e;
  }
  return s.substr(b, e - b);
}

bool parseNumber(const std::string& text, double& out) {
  const std::string s = trim(text);
  if (s.empty() || s == "nan" || s == "NaN" || s == "NAN") {
    out = std::nan("");
    return true;
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

double snapRate(double rate_hz) {
  const double r = std::round(rate_hz);
  return (r > 0 && std::abs(rate_hz - r) <= 1e-3 * r) ? r : rate_hz;
}

}  // namespace petmoco::motion::detail
