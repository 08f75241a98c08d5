// SPDX-License-Identifier: MIT
// The firmware behind the virtual board: the Verilated board core (or the C++ model), advanced
// cycle by cycle with the encoder lines of the stimulus.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stimulus.hpp"

namespace petmoco::vboard {

/// A frame the core sent, and the cycle (from the end of reset) of its first byte.
struct CoreFrame {
  std::vector<std::uint8_t> bytes;
  std::uint64_t cycle = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual const char* name() const = 0;
  /// Cycles since the end of reset (simulated time x 49.152 MHz).
  virtual std::uint64_t cycle() const = 0;
  /// Runs `n` cycles with no frame coming in.
  virtual void advance(std::uint64_t n, LineDriver& lines) = 0;
  /// Feeds one whole frame (byte stream from the destination MAC, no FCS) and runs until the core
  /// is idle again; appends the frames it sent to `replies`. False if the core did not become
  /// idle within a bound (a wedged core: the frame's fate is unknown).
  virtual bool exchange(const std::uint8_t* frame, std::size_t len, LineDriver& lines,
                        std::vector<CoreFrame>& replies) = 0;
};

enum class BackendKind : std::uint8_t { kRtl, kModel };

/// Whether the C++ frame-level model of the board core is part of this build.
bool modelAvailable() noexcept;

/// @throws ConfigError if the backend is not available in this build or board_id is not 0..15.
std::unique_ptr<Backend> makeBackend(BackendKind kind, int board_id, std::uint32_t seed);

}  // namespace petmoco::vboard
