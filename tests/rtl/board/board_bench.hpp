// SPDX-License-Identifier: MIT
// Test bench of the board top: a Verilated board (fpga1394_board, or the QLA build at its pins,
// qla_top_pins) on one side of the KSZ8851 pins and the chip's bus-functional model on the other,
// stepped together every sysclk cycle; plus frame builders written from the protocol tables
// (Ethernet II, ARP, IPv4, ICMP, UDP).
#pragma once

#include <verilated.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "Vfpga1394_board.h"
#include "Vfpga1394_board___024root.h"
// The root header (for the public init_ok/link wires) has anonymous structs: not -Wpedantic clean.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include "Vfpga1394_board___024root.h"
#pragma GCC diagnostic pop
#include "petmoco/ksz8851/ksz8851_bfm.hpp"
#include "petmoco/proto/internet_checksum.hpp"

namespace petmoco::test {

/// Chip reset/wait lengths of the Verilated top: the short ones, which the top uses while its
/// input eth_short_timing_i is 1 (the tests' default), and the top's reference ones (rtl/board).
inline constexpr std::uint64_t kEthResetCycles = 2000;
inline constexpr std::uint64_t kEthWaitCycles = 3000;
inline constexpr std::uint64_t kRefEthResetCycles = 491'520;
inline constexpr std::uint64_t kRefEthWaitCycles = 2'097'152;

/// Which chip reset/wait the top runs (eth_short_timing_i).
enum class ChipTiming { kShort, kReference };

/// BFM timing matching the shortened top: the reset must be as long as the top's, and no access
/// may come before the top's wait has passed.
inline ksz8851::Timing shortTiming() {
  ksz8851::Timing t;
  t.min_reset_cycles = kEthResetCycles;
  t.ready_after_reset_cycles = kEthWaitCycles - 100;
  return t;
}

/// What a bench needs of its top beyond the KSZ8851 pins (same names in every top): the inputs'
/// levels at power-up and the driver's init_ok/link wires. One specialization per top.
template <class Top>
struct BenchTop;

template <>
struct BenchTop<Vfpga1394_board> {
  static void powerUp(Vfpga1394_board& t, ChipTiming chip_timing) {
    t.eth_short_timing_i = chip_timing == ChipTiming::kShort ? 1 : 0;
    t.enc_a_i = 0;
    t.enc_b_i = 0;
    t.enc_i_i = 0;
    t.eth_pme_i = 0;
  }
  static bool initOk(const Vfpga1394_board& t) {
    return t.rootp->fpga1394_board__DOT__eth_init_ok != 0;
  }
  static bool linkUp(const Vfpga1394_board& t) {
    return t.rootp->fpga1394_board__DOT__eth_link != 0;
  }
};

template <class Top>
class BasicBoardBench {
 public:
  explicit BasicBoardBench(std::uint32_t seed, std::uint8_t board_id = 5,
                           const ksz8851::Timing& timing = shortTiming(),
                           ChipTiming chip_timing = ChipTiming::kShort)
      : context_(std::make_unique<VerilatedContext>()),
        chip_(timing),
        init_budget_(chip_timing == ChipTiming::kShort
                         ? 2 * (kEthResetCycles + kEthWaitCycles) + 2000
                         : 2 * (kRefEthResetCycles + kRefEthWaitCycles) + 2000) {
    context_->randReset(2);
    context_->randSeed(static_cast<int>(seed & 0x7FFFFFFF));
    top_ = std::make_unique<Top>(context_.get(), "top");
    top_->clk1394_i = 0;
    top_->wenid_i = static_cast<CData>(~board_id & 0xF);
    BenchTop<Top>::powerUp(*top_, chip_timing);
    top_->eth_irq_n_i = 1;
    top_->eth_sd_i = 0xFFFF;
    top_->eval();
    // Past the FPGA's power-on reset: every register then holds its reset value.
    run(kPorSettleCycles);
  }

  /// The top's power-on reset (16 cycles) plus margin.
  static constexpr std::uint64_t kPorSettleCycles = 24;
  BasicBoardBench(const BasicBoardBench&) = delete;
  BasicBoardBench& operator=(const BasicBoardBench&) = delete;
  ~BasicBoardBench() { top_->final(); }

  Top& top() { return *top_; }
  ksz8851::Ksz8851Bfm& chip() { return chip_; }
  std::uint64_t cycles() const { return cycles_; }

  bool initOk() const { return BenchTop<Top>::initOk(*top_); }
  bool linkUp() const { return BenchTop<Top>::linkUp(*top_); }

  /// One sysclk cycle: rising edge, the chip sees the new pin values and answers, falling edge.
  void tick() {
    top_->clk1394_i = 1;
    top_->eval();
    ksz8851::Pins p;
    p.rst_n = top_->eth_rst_n_o != 0;
    p.cs_n = top_->eth_cs_n_o != 0;
    p.rd_n = top_->eth_rd_n_o != 0;
    p.wr_n = top_->eth_wr_n_o != 0;
    p.cmd = top_->eth_cmd_o != 0;
    p.sd_out = top_->eth_sd_o;
    p.sd_oe = top_->eth_sd_oe_o != 0;
    const ksz8851::Drive d = chip_.step(p);
    top_->eth_sd_i = d.sd_in;
    top_->eth_irq_n_i = d.irq_n ? 1 : 0;
    if (!top_->eth_8_n_o) eight_bit_seen_ = true;
    top_->clk1394_i = 0;
    top_->eval();
    context_->timeInc(1);
    ++cycles_;
    if (on_tick_) on_tick_(*top_, cycles_);
  }

  /// Called at the end of every cycle with the top and the cycle count (other devices on its pins).
  void onTick(std::function<void(Top&, std::uint64_t)> f) { on_tick_ = std::move(f); }

  /// Ticks until `done()` holds or `max_cycles` have passed; returns whether it held.
  bool runUntil(const std::function<bool()>& done, std::uint64_t max_cycles) {
    for (std::uint64_t i = 0; i < max_cycles; ++i) {
      if (done()) return true;
      tick();
    }
    return done();
  }
  void run(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) tick();
  }

  /// Cycles from power-up to an initialized chip with the bench's chip timing, with margin.
  std::uint64_t initBudget() const { return init_budget_; }

  /// Waits for a frame from the chip; empty if none came within `max_cycles`.
  std::vector<std::uint8_t> awaitSent(std::uint64_t max_cycles) {
    runUntil([&] { return !chip_.sentFrames().empty(); }, max_cycles);
    if (chip_.sentFrames().empty()) return {};
    std::vector<std::uint8_t> f = std::move(chip_.sentFrames().front());
    chip_.sentFrames().pop_front();
    return f;
  }

  bool eightBitModeSeen() const { return eight_bit_seen_; }

 private:
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Top> top_;
  ksz8851::Ksz8851Bfm chip_;
  std::uint64_t init_budget_;
  std::uint64_t cycles_ = 0;
  bool eight_bit_seen_ = false;
  std::function<void(Top&, std::uint64_t)> on_tick_;
};

/// The bench of fpga1394_board (the 8-channel build's logic).
using BoardBench = BasicBoardBench<Vfpga1394_board>;

// ---- frames, built by hand from the header tables ----
using Bytes = std::vector<std::uint8_t>;
using Mac = std::array<std::uint8_t, 6>;

inline Mac boardMac(std::uint8_t board_id) { return Mac{0xFA, 0x61, 0x0E, 0x13, 0x94, board_id}; }
inline const Mac kHostMac{0x02, 0x11, 0x22, 0x33, 0x44, 0x55};
inline const Mac kBroadcastMac{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};

inline void put16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}
inline void put32(Bytes& b, std::uint32_t v) {
  put16(b, static_cast<std::uint16_t>(v >> 16));
  put16(b, static_cast<std::uint16_t>(v));
}
inline std::uint16_t get16(const Bytes& b, std::size_t i) {
  return static_cast<std::uint16_t>(b.at(i) << 8 | b.at(i + 1));
}
inline std::uint32_t get32(const Bytes& b, std::size_t i) {
  return static_cast<std::uint32_t>(get16(b, i)) << 16 | get16(b, i + 2);
}

/// The 16-bit one's-complement sum of `n` bytes of `b` from `i`, folded, not inverted.
inline std::uint16_t onesSum(const Bytes& b, std::size_t i, std::size_t n, std::uint32_t add = 0) {
  return proto::onesComplementSum(&b.at(i), n, add);
}

inline Bytes ethHeader(const Mac& dst, const Mac& src, std::uint16_t type) {
  Bytes b;
  b.reserve(64);
  for (std::uint8_t x : dst) b.push_back(x);
  for (std::uint8_t x : src) b.push_back(x);
  put16(b, type);
  return b;
}

/// IPv4 header (20 bytes, DF, TTL 64) + payload, header checksum filled in when `fill_checksum`.
inline Bytes ipv4(std::uint8_t proto, std::uint32_t src, std::uint32_t dst, const Bytes& payload,
                  bool fill_checksum = true) {
  Bytes b;
  b.push_back(0x45);
  b.push_back(0x00);
  put16(b, static_cast<std::uint16_t>(20 + payload.size()));
  put16(b, 0x1234);
  put16(b, 0x4000);
  b.push_back(64);
  b.push_back(proto);
  put16(b, 0);
  put32(b, src);
  put32(b, dst);
  if (fill_checksum) {
    const std::uint16_t c = static_cast<std::uint16_t>(~onesSum(b, 0, 20));
    b[10] = static_cast<std::uint8_t>(c >> 8);
    b[11] = static_cast<std::uint8_t>(c);
  }
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

inline Bytes udp(std::uint16_t sport, std::uint16_t dport, const Bytes& payload) {
  Bytes b;
  put16(b, sport);
  put16(b, dport);
  put16(b, static_cast<std::uint16_t>(8 + payload.size()));
  put16(b, 0);  // no checksum
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

inline Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace petmoco::test
