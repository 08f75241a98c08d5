// SPDX-License-Identifier: MIT
// Runs the plotting script (no shell; the arguments go straight to execv).
#include "plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <vector>

namespace petmoco::experiment {
namespace {

bool readable(const std::string& path) { return access(path.c_str(), R_OK) == 0; }

std::string scriptPath() {
  const std::string source = PETMOCO_EXPERIMENT_PLOT_SCRIPT;
  if (readable(source)) return source;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<std::size_t>(n));
    dir = dir.substr(0, dir.find_last_of('/'));
    const std::string installed = dir + "/../share/petmoco/plot_experiment.py";
    if (readable(installed)) return installed;
  }
  return source;
}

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
  const std::string script = scriptPath();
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
