// SPDX-License-Identifier: MIT
// Shipped data files: $PETMOCO_DATA_DIR, then share/petmoco next to the executable or above it.
#include "petmoco/data_files.hpp"

#include <unistd.h>

#include <cstdlib>
#include <vector>

#include "petmoco/error.hpp"

namespace petmoco {
namespace {

constexpr int kParentLevels = 4;

bool readable(const std::string& path) { return ::access(path.c_str(), R_OK) == 0; }

// The folder of the running executable ("" when /proc/self/exe cannot be read).
std::string executableDir() {
  std::vector<char> buffer(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
  if (n <= 0) return {};
  std::string path(buffer.data(), static_cast<std::size_t>(n));
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

std::vector<std::string> candidates(const std::string& relative) {
  std::vector<std::string> out;
  if (const char* env = std::getenv("PETMOCO_DATA_DIR"); env != nullptr && *env != '\0') {
    out.push_back(std::string(env) + "/" + relative);
  }
  std::string dir = executableDir();
  for (int level = 0; level <= kParentLevels && !dir.empty(); ++level) {
    out.push_back(dir + "/share/petmoco/" + relative);
    const std::size_t slash = dir.find_last_of('/');
    dir = slash == std::string::npos || slash == 0 ? std::string() : dir.substr(0, slash);
  }
  return out;
}

}  // namespace

std::string findDataFile(const std::string& relative) {
  for (const std::string& path : candidates(relative)) {
    if (readable(path)) return path;
  }
  return {};
}

std::string requireDataFile(const std::string& relative) {
  std::string found = findDataFile(relative);
  if (!found.empty()) return found;
  std::string message = "data file " + relative + " not found (set PETMOCO_DATA_DIR); looked in:";
  for (const std::string& path : candidates(relative)) message += " " + path;
  throw ConfigError(message);
}

}  // namespace petmoco
