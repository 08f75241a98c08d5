// SPDX-License-Identifier: MIT
// In-process co-simulation: a net::DatagramHandler that wraps each request datagram into an
// Ethernet/IPv4/UDP frame, feeds it to a board stepper (the reference model or the Verilated RTL)
// and returns the reply's UDP payload. Put a net::InProcessTransport on top and a
// petmoco::board::Board talks to the simulated board without sockets.
//
// This is simulation code: it allocates per frame (the frame builders return vectors). It never
// throws out of handle().
#pragma once

#include <cstdint>
#include <vector>

#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/net/transport.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/simnet/eth_frame.hpp"

namespace petmoco::cosim {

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
  /// Bit rate of the Ethernet link between host and board, bit/s (0: frames take no time on the
  /// wire). With a rate, a request reaches the core its wire time after it was sent (the
  /// snapshot is taken that much later) and a reply reaches the host its wire time after its
  /// first byte left the core. Wire time = (preamble and SFD 8 + frame padded to 60 + FCS 4 +
  /// inter-frame gap 12 bytes) x 8 / rate (IEEE 802.3). The FPGA1394 V2's KSZ8851 is 100 Mb/s.
  double wire_bits_per_s = 0.0;
};

/// Cycles (49.152 MHz) a frame of `frame_bytes` (without FCS) occupies a link of `bits_per_s`
/// (0 for a rate of 0), rounded up.
std::uint64_t wireCycles(std::size_t frame_bytes, double bits_per_s) noexcept;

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
  /// `core` (and `host_clock`) must outlive the handler. With a `host_clock`, each reply sets it
  /// to the reply's arrival at the host (never back): the host stamps what it reads at the time
  /// it has it, as on hardware.
  explicit CoreDatagramHandler(BoardStepper& core, const LinkConfig& link = {},
                               rt::SimulatedClock* host_clock = nullptr);

  void handle(const std::uint8_t* request, std::size_t size, net::Destination dest,
              net::ReplyBuffer& reply) noexcept override;

  BoardStepper& core() { return core_; }
  LinkConfig& link() { return link_; }
  const LinkCounters& counters() const { return counters_; }

 private:
  BoardStepper& core_;
  LinkConfig link_;
  LinkCounters counters_;
  rt::SimulatedClock* host_clock_;
  std::vector<CoreFrame> replies_;
};

}  // namespace petmoco::cosim
