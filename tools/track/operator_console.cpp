// SPDX-License-Identifier: MIT
// petmoco-track's operator console (see operator_console.hpp).
#include "operator_console.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace petmoco::track {

OperatorConsole::OperatorConsole() : thread_([this] { run(); }) {}

OperatorConsole::~OperatorConsole() {
  done_ = true;
  if (thread_.joinable()) thread_.join();
}

const char* OperatorConsole::help() noexcept {
  return "type 'clear' and Enter to clear the stop and resume, 'stop' and Enter (or Ctrl-C) to end";
}

void OperatorConsole::handle(const std::string& line) {
  std::string cmd;
  for (const char ch : line) {
    if (ch != ' ' && ch != '\t' && ch != '\r') cmd += ch;
  }
  if (cmd.empty()) return;
  if (cmd == "clear") {
    clear_ = true;
  } else if (cmd == "stop" || cmd == "quit") {
    stop_ = true;
  } else {
    std::fprintf(stderr, "petmoco-track: unknown command '%s': %s\n", cmd.c_str(), help());
  }
}

void OperatorConsole::run() {
  std::string line;
  char buffer[256];
  while (!done_.load()) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int r = ::poll(&p, 1, 100);
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (r == 0) continue;
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;  // end of input or an error
    for (ssize_t i = 0; i < n; ++i) {
      if (buffer[i] == '\n') {
        handle(line);
        line.clear();
      } else if (line.size() < 256) {
        line += buffer[i];
      }
    }
  }
  open_ = false;
}

}  // namespace petmoco::track
