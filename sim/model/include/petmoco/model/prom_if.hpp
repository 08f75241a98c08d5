// SPDX-License-Identifier: MIT
// Cycle-accurate reference model of the M25P16 PROM interface rtl/prom/prom_if.v (docs/prom.md):
// the register protocol of the dVRK host's PROM functions and the SPI master, cycle by cycle.
#pragma once

#include <array>
#include <cstdint>

namespace petmoco::model {

/// Everything prom_if sees in one cycle (the values before the clock edge).
struct PromIfInputs {
  bool rst = false;
  bool we = false;
  std::uint16_t waddr = 0;
  std::uint32_t wdata = 0;
  std::uint16_t raddr = 0;
  bool miso = false;
};

/// prom_if's outputs (registered ones as after the last edge; hit is combinational in raddr).
struct PromIfOutputs {
  std::uint32_t rdata = 0;
  bool sclk = false;
  bool mosi = false;
  bool cs_n = true;
};

class PromIf {
 public:
  explicit PromIf(int deselect_cycles = 5);

  /// One rising clock edge with these inputs.
  void step(const PromIfInputs& in);
  PromIfOutputs outputs() const;
  /// hit_o for a read address (status 0x0008, result 0x0009, buffer 0x2000..0x2FFF).
  static bool hit(std::uint16_t raddr);

  bool idle() const { return state_ == kIdle; }
  std::uint8_t errors() const { return err_; }  ///< status [26:24]
  std::uint32_t status() const;                 ///< the status register now
  /// What a read of `raddr` shows in the current state: status (0x0008), result (0x0009), the
  /// buffer's quadlet raddr mod 64 (0x2000..0x2FFF), 0 elsewhere (the frame-level core's view; the
  /// RTL's data comes one edge after the address, from the state then).
  std::uint32_t peek(std::uint16_t raddr) const;

 private:
  enum State : std::uint8_t { kIdle = 0, kSelect, kRise, kFall, kLoad, kEnd, kGap };

  int gap_len_;
  State state_ = kIdle;
  bool cs_n_ = true;
  bool sclk_ = false;
  std::uint32_t sh_ = 0;  ///< MOSI = bit 31
  int tx_left_ = 0;
  int rx_bits_ = 0;  ///< bits to receive - 1 (per quadlet for READ)
  int rx_bit_ = 0;
  bool rx_on_ = false;
  bool rx_quads_ = false;
  std::uint32_t in_ = 0;
  int rx_idx_ = 0;  ///< 7 bits
  bool stream_ = false;
  int written_ = 0;
  int sent_ = 0;
  int gap_ = 0;
  std::uint8_t err_ = 0;
  bool rd_buf_ = false, rd_status_ = false, rd_result_ = false;  ///< what the last address selected
  std::array<std::uint32_t, 128> tx_ram_{};
  std::array<std::uint32_t, 64> rx_ram_{};
  std::uint32_t tx_rdata_ = 0;  ///< the RAMs' registered outputs
  std::uint32_t rx_rdata_ = 0;
};

}  // namespace petmoco::model
