// SPDX-License-Identifier: MIT
// InProcessRtdeStream: a ur::ByteStream bound to an RtdeSession of a UrController, so the RTDE
// client runs against the simulator without sockets (lock-step co-simulation, tests).
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "petmoco/ur/byte_stream.hpp"
#include "petmoco/ursim/rtde_session.hpp"

namespace petmoco::ursim {

/// The same bytes as on the wire: what the client writes goes through the session's codec into
/// the controller's registers; the session's replies and data packages come back through the
/// client's framer. The caller steps the controller. Automatic delivery (default): read() first
/// runs the session's onCycle() once when the controller has advanced since the last read (only
/// the newest cycle is sent, as a controller that skips packages). Manual delivery: a
/// co-simulation that steps the controller ahead calls captureCycle() after each step, keeps the
/// bytes, and deliver()s them when they arrive; writes are stamped with setArrivalTime().
class InProcessRtdeStream final : public ur::ByteStream {
 public:
  explicit InProcessRtdeStream(UrController& controller, RtdeInputOwnership* ownership = nullptr);

  long read(std::uint8_t* buf, std::size_t capacity,
            std::chrono::microseconds timeout) noexcept override;
  bool write(const std::uint8_t* data, std::size_t n) noexcept override;
  bool isOpen() const noexcept override { return open_; }
  void close() noexcept { open_ = false; }

  void setManualDelivery(bool on) noexcept { manual_ = on; }
  /// Manual delivery: runs onCycle() for the cycle that just ended and moves everything the
  /// session queued into `out` (returns the bytes; replies to set-up requests included).
  std::vector<std::uint8_t> captureCycle();
  /// Manual delivery: bytes captured earlier arrive now.
  void deliver(const std::uint8_t* data, std::size_t n);
  /// Controller time of the writes that follow (NaN: the controller's time).
  void setArrivalTime(double controller_time_s) noexcept { arrival_s_ = controller_time_s; }

  RtdeSession& session() noexcept { return session_; }

 private:
  UrController& controller_;
  RtdeSession session_;
  std::vector<std::uint8_t> readable_;
  std::size_t read_pos_ = 0;
  std::uint64_t seen_cycles_ = ~std::uint64_t{0};
  bool manual_ = false;
  bool open_ = true;
  double arrival_s_ = std::numeric_limits<double>::quiet_NaN();
};

/// Hands a URScript program (or any text) to the controller line by line, as the real-time port
/// would (e.g. formatControlScript()).
void submitProgram(UrController& controller, std::string_view text);

}  // namespace petmoco::ursim
