// SPDX-License-Identifier: MIT
// The tools' shared option spellings (docs/tools.md): an option renamed to the shared spelling
// keeps its old one for a while, rewritten before CLI11 parses, with a warning.
#pragma once

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace petmoco::tools {

/// One renamed option: the old spelling and the shared one that replaces it.
struct DeprecatedSpelling {
  const char* old_name;  ///< e.g. "--backend"
  const char* new_name;  ///< e.g. "--firmware"
};

/// The command line with every deprecated spelling replaced by its shared one (also in the
/// --old=value form; nothing after a "--"), warning on stderr once per spelling used. Call it
/// before CLI11 parses; the returned object keeps the strings alive for the argv it hands out.
class CommandLine {
 public:
  CommandLine(int argc, char** argv, const char* tool,
              const std::vector<DeprecatedSpelling>& renamed) {
    args_.reserve(static_cast<std::size_t>(argc));
    bool options_end = false;
    for (int i = 0; i < argc; ++i) {
      std::string a = argv[i];
      if (i > 0 && !options_end) {
        if (a == "--") {
          options_end = true;
        } else {
          for (const DeprecatedSpelling& r : renamed) {
            const std::string old_name = r.old_name;
            if (a == old_name || a.rfind(old_name + "=", 0) == 0) {
              std::fprintf(stderr, "%s: %s is deprecated, use %s\n", tool, r.old_name, r.new_name);
              a = r.new_name + a.substr(old_name.size());
              break;
            }
          }
        }
      }
      args_.push_back(std::move(a));
    }
    for (std::string& a : args_) argv_.push_back(a.data());
    argv_.push_back(nullptr);
  }
  int argc() const { return static_cast<int>(args_.size()); }
  char** argv() { return argv_.data(); }

 private:
  std::vector<std::string> args_;
  std::vector<char*> argv_;
};

/// The --help footer that names the deprecated spellings.
inline std::string deprecatedFooter(const std::vector<DeprecatedSpelling>& renamed) {
  std::string s = "Deprecated spellings (still accepted, with a warning):";
  for (const DeprecatedSpelling& r : renamed) {
    s += std::string(" ") + r.old_name + " (use " + r.new_name + ")";
  }
  return s;
}

}  // namespace petmoco::tools
