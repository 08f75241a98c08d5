// SPDX-License-Identifier: MIT
// In-process co-simulation: a net::DatagramHandler that wraps each request datagram into an
// Ethernet/IPv4/UDP frame, feeds it to a simulated board core (the C++ frame-level model here, the
// Verilated RTL in rtl_core.hpp) with moving encoder lines, and returns the reply's UDP payload.
// Put a net::InProcessTransport on top and a petmoco::board::Board talks to it without sockets.
//
// This is simulation code: it allocates per frame (the frame builders return vectors). It never
// throws out of handle().
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "petmoco/model/board_core.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/net/transport.hpp"
#include "petmoco/simnet/eth_frame.hpp"

namespace petmoco::cosim {

inline constexpr int kChannels = 8;
inline constexpr double kSysclkHz = 49.152e6;

/// The x4 encoder position of channel `channel` (1..8) at `cycle` (sysclk cycles since the end of
/// the core's reset). Default: every channel at 0.
using PositionSource = std::function<std::int64_t(int channel, std::uint64_t cycle)>;

/// Raw encoder lines of the 8 channels (bit k = channel k+1).
struct Lines {
  std::uint8_t a = 0, b = 0, index = 0;
};
/// Lines of `positions` at `cycle` (plant::levelsAt, index every `counts_per_rev` counts).
Lines linesAt(const PositionSource& positions, std::uint64_t cycle, std::int64_t counts_per_rev);

/// A board core advanced one sysclk cycle at a time.
class CoreBackend {
 public:
  virtual ~CoreBackend() = default;
  virtual const char* name() const = 0;
  /// Cycles since the end of reset.
  virtual std::uint64_t cycle() const = 0;
  /// Runs `n` cycles with no frame coming in.
  virtual void advance(std::uint64_t n) = 0;
  /// Feeds one whole frame (destination MAC to the last byte) and runs until the core is idle
  /// again; appends the frames it sent. False if the core did not go idle within a bound.
  virtual bool exchange(const std::vector<std::uint8_t>& frame,
                        std::vector<std::vector<std::uint8_t>>& replies) = 0;
};

/// petmoco::model::BoardCore with the cycle-accurate EncBank stepped every cycle, following the
/// timing rules of docs/board.md §8: n bytes take n cycles, the frame is decided in the cycle after
/// its last byte, the snapshot strobe and channel writes go on the edges from the decision edge,
/// the reply starts 16 cycles after the decision and takes one cycle per byte.
class ModelCore final : public CoreBackend {
 public:
  static constexpr std::uint64_t kTurnaround = 16;

  /// @throws ConfigError if board_id is not 0..15.
  explicit ModelCore(int board_id, PositionSource positions = {},
                     std::int64_t counts_per_rev = 3000);

  const char* name() const override { return "model"; }
  std::uint64_t cycle() const override { return cycle_; }
  void advance(std::uint64_t n) override;
  bool exchange(const std::vector<std::uint8_t>& frame,
                std::vector<std::vector<std::uint8_t>>& replies) override;

  const model::BoardCore& core() const { return core_; }
  const model::EncBank& bank() const { return bank_; }

 private:
  void step(bool snap = false, const model::EncWrite* write = nullptr);

  model::BoardCore core_;
  model::EncBank bank_;
  PositionSource positions_;
  std::int64_t counts_per_rev_;
  std::uint64_t cycle_ = 0;
  std::array<Lines, 2> sync_{};  // the raw lines one and two cycles ago (DIGIN's synchronizer)
};

/// How request datagrams are put into frames.
struct LinkConfig {
  int board_id = 0;  ///< the board's MAC FA:61:0E:13:94:0N
  simnet::Mac host_mac{0x02, 0x50, 0x4D, 0x43, 0x00, 0x02};
  simnet::Ip4 host_ip = simnet::ip4(127, 0, 0, 1);
  simnet::Ip4 board_ip = simnet::ip4(127, 0, 0, 1);            ///< destination of unicasts
  simnet::Ip4 broadcast_ip = simnet::ip4(127, 255, 255, 255);  ///< destination of broadcasts
  std::uint16_t host_port = 49152;
  /// Idle cycles run before each request: simulated time between requests (0: back to back).
  std::uint64_t idle_cycles_before_request = 0;
};

/// What the handler saw.
struct LinkCounters {
  std::uint64_t requests = 0;
  std::uint64_t replies = 0;         ///< UDP replies handed back
  std::uint64_t non_udp_frames = 0;  ///< frames the core sent that were not IPv4/UDP
  std::uint64_t extra_frames = 0;    ///< further replies to one request (not handed back)
  std::uint64_t wedged = 0;          ///< frames after which the core did not go idle
  std::uint64_t failures = 0;        ///< exceptions caught (allocation) while handling
};

/// The DatagramHandler: one request datagram in, at most one reply datagram out.
class CoreDatagramHandler final : public net::DatagramHandler {
 public:
  CoreDatagramHandler(CoreBackend& core, const LinkConfig& link = {});

  void handle(const std::uint8_t* request, std::size_t size, net::Destination dest,
              net::ReplyBuffer& reply) noexcept override;

  CoreBackend& core() { return core_; }
  LinkConfig& link() { return link_; }
  const LinkCounters& counters() const { return counters_; }

 private:
  CoreBackend& core_;
  LinkConfig link_;
  LinkCounters counters_;
  std::vector<std::vector<std::uint8_t>> replies_;
};

}  // namespace petmoco::cosim
