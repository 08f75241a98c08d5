// SPDX-License-Identifier: MIT
// flushStdout and sameFile (see tool_main.hpp).
#include "tool_main.hpp"

#include <sys/stat.h>

#include <iostream>

namespace petmoco::tools {

bool flushStdout() noexcept {
  bool ok = true;
  try {
    std::cout.flush();
    ok = static_cast<bool>(std::cout);
  } catch (...) {
    ok = false;
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) ok = false;
  return ok;
}

int exitAfterParse(const char* tool, const CLI::App& app, const CLI::ParseError& e) noexcept {
  int rc = kExitUsage;
  try {
    rc = app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (...) {
    rc = kExitFailure;
  }
  if (!flushStdout()) {
    std::fprintf(stderr, "%s: writing standard output failed\n", tool);
    if (rc == kExitOk) rc = kExitFailure;
  }
  return rc;
}

bool sameFile(const std::string& a, const std::string& b) noexcept {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace petmoco::tools
