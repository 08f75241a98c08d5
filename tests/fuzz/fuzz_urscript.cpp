// SPDX-License-Identifier: MIT
// Fuzz target: the simulator's URScript and dashboard parsers, and the controller running what
// they accept. Nothing throws, and the simulated robot's state stays finite.
#include <cmath>
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "petmoco/ursim/controller.hpp"
#include "petmoco/ursim/script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace petmoco::ursim;
  const std::string line(reinterpret_cast<const char*>(data), size);
  ScriptCommand command;
  std::string error;
  parseScriptLine(line, command, error);
  static UrController controller;  // one controller across inputs: state carries over, as live
  controller.submitScript(line);
  controller.step();
  controller.dashboard(line);
  for (const double q : controller.state().q_actual) {
    if (!std::isfinite(q)) std::abort();
  }
  return 0;
}
