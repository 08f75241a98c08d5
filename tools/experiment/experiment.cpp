// SPDX-License-Identifier: MIT
// The experiment registry.
#include "experiment.hpp"

#include <cstdio>

namespace petmoco::experiment {

std::vector<Experiment>& registry() {
  static std::vector<Experiment> r;
  return r;
}

void Context::progress(const std::string& line) const {
  if (!options_.progress) return;
  std::fprintf(stderr, "petmoco-experiment: %s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace petmoco::experiment
