// SPDX-License-Identifier: MIT
// Reference model of rtl/prom/prom_if.v, written from the same specification (docs/prom.md).
#include "petmoco/model/prom_if.hpp"

#include <stdexcept>

namespace petmoco::model {
namespace {

struct Opcode {
  int tx_bits = 0;  ///< 0: unknown
  bool rx = false;
  int rx_bits = 0;  ///< bits to receive - 1 (31 for READ: per quadlet)
  bool rx_quads = false;
};

Opcode decode(std::uint8_t op) {
  switch (op) {
    case 0x06:  // WREN
    case 0x04:  // WRDI
    case 0xC7:  // BE
    case 0xB9:  // DP
      return {8, false, 0, false};
    case 0x05:  // RDSR
      return {8, true, 7, false};
    case 0x9F:  // RDID
      return {8, true, 23, false};
    case 0x01:  // WRSR
      return {16, false, 0, false};
    case 0xD8:  // SE
      return {32, false, 0, false};
    case 0xAB:  // RES
      return {32, true, 7, false};
    case 0x03:  // READ
      return {32, true, 31, true};
    case 0x0B:  // FAST_READ
      return {40, true, 31, true};
    default:
      return {};
  }
}

}  // namespace

PromIf::PromIf(int deselect_cycles) : gap_len_(deselect_cycles) {
  if (deselect_cycles < 1 || deselect_cycles > 15) {
    throw std::invalid_argument("PromIf: deselect_cycles must be 1..15");
  }
}

bool PromIf::hit(std::uint16_t raddr) {
  const bool main_board = (raddr & 0xF000u) == 0 && (raddr & 0x00F0u) == 0;
  const unsigned reg = raddr & 0xFu;
  return (main_board && (reg == 8 || reg == 9)) || (raddr & 0xF000u) == 0x2000u;
}

std::uint32_t PromIf::status() const {
  return (static_cast<std::uint32_t>(err_) << 24) | (static_cast<std::uint32_t>(cs_n_) << 7) |
         (static_cast<std::uint32_t>(sclk_) << 6) |
         (static_cast<std::uint32_t>((sh_ >> 31) & 1u) << 4) |
         (static_cast<std::uint32_t>(stream_) << 3) | static_cast<std::uint32_t>(state_);
}

std::uint32_t PromIf::peek(std::uint16_t raddr) const {
  const bool main_board = (raddr & 0xF000u) == 0 && (raddr & 0x00F0u) == 0;
  if (main_board && (raddr & 0xFu) == 8) return status();
  if (main_board && (raddr & 0xFu) == 9) return in_;
  if ((raddr & 0xF000u) == 0x2000u) return rx_ram_[raddr & 0x3Fu];
  return 0u;
}

PromIfOutputs PromIf::outputs() const {
  PromIfOutputs o;
  o.rdata = rd_buf_ ? rx_rdata_ : rd_status_ ? status() : rd_result_ ? in_ : 0u;
  o.sclk = sclk_;
  o.mosi = ((sh_ >> 31) & 1u) != 0;
  o.cs_n = cs_n_;
  return o;
}

void PromIf::step(const PromIfInputs& in) {
  // The RAMs' read ports (read-first) and the registered read data, from the state before the edge.
  const std::uint32_t next_tx_rdata = tx_ram_[static_cast<std::size_t>(sent_ & 0x7F)];
  const std::uint32_t next_rx_rdata = rx_ram_[in.raddr & 0x3Fu];
  const bool main_board_r = (in.raddr & 0xF000u) == 0 && (in.raddr & 0x00F0u) == 0;
  const bool next_rd_status = main_board_r && (in.raddr & 0xFu) == 8;
  const bool next_rd_result = main_board_r && (in.raddr & 0xFu) == 9;
  const bool next_rd_buf = (in.raddr & 0xF000u) == 0x2000u;

  // ---- decode ----
  const bool main_board_w = (in.waddr & 0xF000u) == 0 && (in.waddr & 0x00F0u) == 0;
  const bool cmd_we = in.we && main_board_w && (in.waddr & 0xFu) == 8;
  const bool blk_we = in.we && (in.waddr & 0xF000u) == 0x2000u;
  const int blk_k = in.waddr & 0x7F;
  const bool blk_in_range = (in.waddr & 0x0F80u) == 0 && blk_k <= 64;
  const Opcode op = decode(static_cast<std::uint8_t>(in.wdata >> 24));
  const bool busy = state_ != kIdle;
  const bool cmd_start = cmd_we && !busy && op.tx_bits != 0;
  const bool blk_start = blk_we && !busy && blk_k == 0 && blk_in_range;
  const bool blk_next = blk_we && stream_ && blk_in_range && blk_k == written_ && blk_k != 0;
  const bool blk_store = blk_start || blk_next;

  State state = state_;
  bool cs_n = cs_n_, sclk = sclk_, stream = stream_, rx_quads = rx_quads_;
  std::uint32_t sh = sh_;
  int tx_left = tx_left_, rx_bits = rx_bits_, rx_bit = rx_bit_, rx_idx = rx_idx_;
  int written = written_, sent = sent_;
  bool rx_on = rx_on_;
  int gap = gap_;
  std::uint32_t in_sh = in_;
  std::uint8_t err = err_;
  bool rx_we = false;

  if (cmd_we) {
    if (busy) {
      err |= 0x01;
    } else if (op.tx_bits == 0 && (in.wdata >> 24) != 0) {
      err |= 0x04;
    }
  }
  if (blk_we && !blk_store) err |= (busy && blk_k == 0) ? 0x01 : 0x02;
  if (blk_next) written = (written_ + 1) & 0x7F;

  switch (state_) {
    case kIdle:
      if (cmd_start) {
        sh = in.wdata;
        tx_left = op.tx_bits;
        rx_bits = op.rx_bits;
        rx_on = op.rx;
        rx_quads = op.rx_quads;
        state = kSelect;
      } else if (blk_start) {
        sh = in.wdata;
        tx_left = 32;
        rx_on = false;
        rx_quads = false;
        stream = true;
        written = 1;
        sent = 1;
        state = kSelect;
      }
      if (cmd_start || blk_start) {
        in_sh = 0;
        rx_bit = 0;
        rx_idx = 0;
        err = 0;
      }
      break;
    case kSelect:
      cs_n = false;
      state = kRise;
      break;
    case kRise:
      sclk = true;
      if (tx_left_ == 0) in_sh = (in_ << 1) | (in.miso ? 1u : 0u);
      state = kFall;
      break;
    case kFall:
      sclk = false;
      state = kRise;
      if (tx_left_ != 0) {
        sh = sh_ << 1;
        tx_left = tx_left_ - 1;
        if (tx_left_ == 1) {
          if (stream_) {
            state = sent_ != written_ ? kLoad : kEnd;
          } else if (!rx_on_) {
            state = kEnd;
          }
        }
      } else {
        rx_bit = (rx_bit_ + 1) & 0x1F;
        if (rx_bit_ == rx_bits_) {  // the last bit (of a quadlet, for READ)
          rx_bit = 0;
          if (rx_quads_) {
            rx_we = true;
            rx_idx = (rx_idx_ + 1) & 0x7F;
            if (rx_idx_ == 63) state = kEnd;
          } else {
            state = kEnd;
          }
        }
      }
      break;
    case kLoad:
      sh = tx_rdata_;
      tx_left = 32;
      sent = (sent_ + 1) & 0x7F;
      state = kRise;
      break;
    case kEnd:
      cs_n = true;
      sh = 0;
      // The result register is the receive register: the count once the transaction is over.
      if (stream_) {
        in_sh = static_cast<std::uint32_t>(sent_);
      } else if (rx_quads_) {
        in_sh = static_cast<std::uint32_t>(rx_idx_);
      }
      stream = false;
      gap = gap_len_;
      state = kGap;
      break;
    case kGap:
      gap = (gap_ - 1) & 0xF;
      if (gap_ <= 1) state = kIdle;
      break;
  }

  // ---- the edge ----
  if (blk_store) tx_ram_[static_cast<std::size_t>(blk_k)] = in.wdata;
  if (rx_we) rx_ram_[static_cast<std::size_t>(rx_idx_ & 0x3F)] = in_;
  tx_rdata_ = next_tx_rdata;
  rx_rdata_ = next_rx_rdata;
  if (in.rst) {  // every register but the RAMs (which have no reset) to its reset value
    const auto tx_ram = tx_ram_;
    const auto rx_ram = rx_ram_;
    const std::uint32_t tx_rdata = tx_rdata_, rx_rdata = rx_rdata_;
    *this = PromIf(gap_len_);
    tx_ram_ = tx_ram;
    rx_ram_ = rx_ram;
    tx_rdata_ = tx_rdata;
    rx_rdata_ = rx_rdata;
    return;
  }
  rd_buf_ = next_rd_buf;
  rd_status_ = next_rd_status;
  rd_result_ = next_rd_result;
  state_ = state;
  cs_n_ = cs_n;
  sclk_ = sclk;
  sh_ = sh;
  tx_left_ = tx_left;
  rx_bits_ = rx_bits;
  rx_bit_ = rx_bit;
  rx_on_ = rx_on;
  rx_quads_ = rx_quads;
  in_ = in_sh;
  rx_idx_ = rx_idx;
  stream_ = stream;
  written_ = written;
  sent_ = sent;
  gap_ = gap;
  err_ = err;
}

}  // namespace petmoco::model
