// SPDX-License-Identifier: MIT
// petmoco-track's operator console: commands typed at its standard input while it runs
// (docs/safety.md, "Stops latch; only the operator clears them").
#pragma once

#include <atomic>
#include <string>
#include <thread>

namespace petmoco::track {

/// Reads lines from standard input on its own thread: `clear` asks to clear a latched safety
/// stop, `stop` (or `quit`) asks for an operator stop. Unknown lines are answered with the list of
/// commands. End of input (a closed pipe, /dev/null) means nobody can clear a stop: the run then
/// ends at its first stop. The real-time loop only polls the flags.
class OperatorConsole {
 public:
  OperatorConsole();
  ~OperatorConsole();
  OperatorConsole(const OperatorConsole&) = delete;
  OperatorConsole& operator=(const OperatorConsole&) = delete;

  /// True once (per `clear` typed) after the operator typed `clear`.
  bool takeClear() noexcept { return clear_.exchange(false); }
  /// True after the operator typed `stop` or `quit`.
  bool stopRequested() const noexcept { return stop_.load(); }
  /// False once standard input has ended or failed (no operator can clear a stop).
  bool open() const noexcept { return open_.load(); }

  /// The commands, for --help and the stop message.
  static const char* help() noexcept;

 private:
  void run();
  void handle(const std::string& line);

  std::atomic<bool> clear_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> open_{true};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace petmoco::track
