// SPDX-License-Identifier: MIT
// Runs the plotting script (no shell; the arguments go straight to execv).
#include "plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <vector>

#include "../common/data_paths.hpp"
#include "petmoco/error.hpp"

namespace petmoco::experiment {
namespace {

int runProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string plot(Context& ctx, const std::string& kind, const std::string& png) {
  if (!ctx.options().plots) return "";
  std::string script;
  try {
    script = tools::shippedFile("plot_experiment.py", ctx.options().data_dir);
  } catch (const ConfigError& e) {
    ctx.note("The figure " + png + " was not drawn: " + e.what() + ".");
    return "";
  }
  const int rc = runProgram({ctx.options().python, script, kind, ctx.dir(), ctx.path(png)});
  if (rc != 0) {
    ctx.note("The figure " + png + " was not drawn: " + ctx.options().python + " " + script +
             " exited with " + std::to_string(rc) +
             " (needs Debian's python3-matplotlib; --no-plots skips the figures).");
    return "";
  }
  return png;
}

}  // namespace petmoco::experiment
