// SPDX-License-Identifier: MIT
// Pin-level bus-functional model of the KSZ8851-16MLL (see the header for what it models).
#include "petmoco/ksz8851/ksz8851_bfm.hpp"

#include <algorithm>
#include <cstdio>

#include "petmoco/proto/internet_checksum.hpp"

namespace petmoco::ksz8851 {
namespace {

using proto::internetChecksum;

std::uint32_t crc32(const std::vector<std::uint8_t>& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ ((crc & 1u) ? 0xEDB88320u : 0u);
  }
  return ~crc;
}

std::size_t roundUp4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

std::string hex16(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%04x", v);
  return buf;
}

}  // namespace

Ksz8851Bfm::Ksz8851Bfm(const Timing& timing, std::uint16_t chip_id)
    : timing_(timing), chip_id_(chip_id) {
  chipReset();
}

void Ksz8851Bfm::violation(const std::string& what) {
  violations_.push_back(Violation{cycle_, what});
}

void Ksz8851Bfm::chipReset() {
  std::fill(std::begin(regs_), std::end(regs_), std::uint16_t{0});
  // Reset values of the registers the driver touches (the rest read as 0 here).
  regs_[reg::kRxfctr / 2] = 0x0000;
  regs_[reg::kRxqcr / 2] = 0x0000;
  isr_ = 0;
  metfe_ = false;
  cmd_pending_ = false;
  rx_queue_.clear();
  rx_word_ = 0;
  tx_build_.clear();
  tx_building_ = false;
  tx_word_ = 0;
  tx_queue_.clear();
  tx_queued_bytes_ = 0;
}

std::size_t Ksz8851Bfm::txFree() const {
  const std::size_t used = tx_queued_bytes_ + (tx_building_ ? roundUp4(tx_len_) + 4 : 0);
  return used >= kTxMemoryBytes ? 0 : kTxMemoryBytes - used;
}

std::uint16_t Ksz8851Bfm::reg(std::uint8_t addr) const {
  switch (addr) {
    case reg::kCider:
      return chip_id_;
    case reg::kIsr:
      return isr_;
    case reg::kTxmir:
      return static_cast<std::uint16_t>(txFree() & 0x1FFF);
    case reg::kRxfhsr:
      return rx_queue_.empty() ? 0 : rx_queue_.front().status;
    case reg::kRxfhbcr:
      return rx_queue_.empty() ? 0 : static_cast<std::uint16_t>(rx_queue_.front().bytes.size());
    case reg::kRxfctr: {
      const std::size_t n = std::min<std::size_t>(rx_queue_.size(), 255);
      return static_cast<std::uint16_t>(n << 8 | (regs_[reg::kRxfctr / 2] & 0xFF));
    }
    case reg::kRxqcr: {
      std::uint16_t v = regs_[reg::kRxqcr / 2] & 0x02F8;  // RRXEF reads 0 once done
      const std::uint16_t threshold = regs_[reg::kRxfctr / 2] & 0xFF;
      if (!rx_queue_.empty() && rx_queue_.size() >= threshold) v |= bits::kRxqcrRxfcts;
      return v;
    }
    case reg::kTxqcr:
      return static_cast<std::uint16_t>((regs_[reg::kTxqcr / 2] & 0x0006) |
                                        (metfe_ ? bits::kTxqcrMetfe : 0));
    case reg::kP1mbsr:
      return static_cast<std::uint16_t>(0x7808 | (link_ ? 0x0024 : 0x0000));
    default:
      return regs_[addr / 2];
  }
}

void Ksz8851Bfm::setLink(bool up) {
  if (up != link_) isr_ |= bits::kIrqLci;
  link_ = up;
}

bool Ksz8851Bfm::macAccepts(const std::vector<std::uint8_t>& f) const {
  const std::uint16_t rxcr1 = regs_[reg::kRxcr1 / 2];
  const bool broadcast = std::all_of(f.begin(), f.begin() + 6, [](auto b) { return b == 0xFF; });
  const bool multicast = !broadcast && (f[0] & 0x01) != 0;
  if (broadcast) return (rxcr1 & bits::kRxcr1Rxbe) != 0;
  if (multicast) return (rxcr1 & bits::kRxcr1Rxme) != 0;
  if ((rxcr1 & bits::kRxcr1Rxue) == 0) return false;
  if ((rxcr1 & bits::kRxcr1Rxpafma) == 0) return true;
  const std::uint16_t h = regs_[reg::kMarh / 2], m = regs_[reg::kMarm / 2],
                      l = regs_[reg::kMarl / 2];
  const std::uint8_t mac[6] = {static_cast<std::uint8_t>(h >> 8), static_cast<std::uint8_t>(h),
                               static_cast<std::uint8_t>(m >> 8), static_cast<std::uint8_t>(m),
                               static_cast<std::uint8_t>(l >> 8), static_cast<std::uint8_t>(l)};
  return std::equal(mac, mac + 6, f.begin());
}

void Ksz8851Bfm::receiveFrame(const std::vector<std::uint8_t>& frame, std::uint16_t error_status) {
  const std::uint16_t rxcr1 = regs_[reg::kRxcr1 / 2];
  if (!rst_n_ || cycle_ < ready_at_ || (rxcr1 & bits::kRxcr1Rxe) == 0 || frame.size() < 6 ||
      !macAccepts(frame)) {
    ++rx_dropped_;
    return;
  }
  RxEntry e;
  e.bytes = frame;
  const std::uint32_t fcs = crc32(frame);
  for (int k = 0; k < 4; ++k) e.bytes.push_back(static_cast<std::uint8_t>(fcs >> (8 * k)));
  const bool broadcast =
      std::all_of(frame.begin(), frame.begin() + 6, [](auto b) { return b == 0xFF; });
  e.status = static_cast<std::uint16_t>(bits::kRxfhsrValid | error_status |
                                        (broadcast              ? bits::kRxfhsrBroadcast
                                         : (frame[0] & 1u) != 0 ? bits::kRxfhsrMulticast
                                                                : bits::kRxfhsrUnicast));
  rx_queue_.push_back(std::move(e));
  const std::uint16_t threshold = regs_[reg::kRxfctr / 2] & 0xFF;
  const bool count_mode = (regs_[reg::kRxqcr / 2] & bits::kRxqcrRxfcte) != 0;
  if (!count_mode || rx_queue_.size() >= threshold) isr_ |= bits::kIrqRxi;
}

void Ksz8851Bfm::receiveInvalidFrame(const std::vector<std::uint8_t>& frame) {
  const std::size_t before = rx_queue_.size();
  receiveFrame(frame);
  if (rx_queue_.size() > before)
    rx_queue_.back().status &= static_cast<std::uint16_t>(~bits::kRxfhsrValid);
}

std::uint16_t Ksz8851Bfm::readRegister(std::uint8_t addr) { return reg(addr); }

void Ksz8851Bfm::writeRegister(std::uint8_t addr, std::uint16_t value) {
  reg_writes_.push_back(RegWrite{cycle_, addr, value});
  switch (addr) {
    case reg::kIsr:
      isr_ = static_cast<std::uint16_t>(isr_ & ~value);
      return;
    case reg::kCider:
    case reg::kTxmir:
    case reg::kRxfhsr:
    case reg::kRxfhbcr:
    case reg::kP1mbsr:
      return;  // read-only
    case reg::kRxqcr: {
      const std::uint16_t old = regs_[reg::kRxqcr / 2];
      regs_[addr / 2] = static_cast<std::uint16_t>(value & ~bits::kRxqcrRrxef);
      const bool sda_was = (old & bits::kRxqcrSda) != 0;
      const bool sda_now = (value & bits::kRxqcrSda) != 0;
      if ((value & bits::kRxqcrRrxef) != 0) {
        if (rx_queue_.empty()) {
          violation("RXQCR.RRXEF with no frame in the RX queue");
        } else {
          rx_queue_.pop_front();
          ++rx_released_;
        }
        rx_word_ = 0;
      }
      if (!sda_was && sda_now) {
        rx_word_ = 0;
        tx_word_ = 0;
      }
      if (sda_was && !sda_now) {
        if (rx_word_ > 0 && !rx_queue_.empty()) {
          const std::size_t words = 3 + roundUp4(rx_queue_.front().bytes.size()) / 2;
          if (rx_word_ >= words && (value & bits::kRxqcrAdrfe) != 0) {
            rx_queue_.pop_front();  // auto-dequeue after the whole frame was read
          }
        }
        rx_word_ = 0;
        if (tx_building_) {
          if (tx_word_ < 2 || tx_word_ < 2 + roundUp4(tx_len_) / 2) {
            violation("SDA cleared before the TX frame was written whole");
          }
        }
      }
      return;
    }
    case reg::kTxqcr:
      regs_[addr / 2] = static_cast<std::uint16_t>(value & 0x0006);
      if ((value & bits::kTxqcrMetfe) != 0) {
        if (!tx_building_ || tx_word_ < 2 + roundUp4(tx_len_) / 2) {
          violation("TXQCR.METFE without a whole frame in the TX buffer");
        } else {
          tx_queued_bytes_ += roundUp4(tx_len_) + 4;
          tx_queue_.push_back(
              std::vector<std::uint8_t>(tx_build_.begin(), tx_build_.begin() + tx_len_));
        }
        tx_building_ = false;
        tx_build_.clear();
        metfe_ = true;
        metfe_until_ = cycle_ + static_cast<std::uint64_t>(timing_.tx_enqueue_cycles);
      }
      return;
    default:
      regs_[addr / 2] = value;
      return;
  }
}

std::uint16_t Ksz8851Bfm::rxFifoRead() {
  if (rx_queue_.empty()) {
    violation("RX FIFO read with no frame in the queue");
    return 0;
  }
  if ((regs_[reg::kRxfdpr / 2] & bits::kFdprAutoInc) == 0) {
    violation("RX FIFO read without RXFDPR auto-increment");
  }
  const RxEntry& e = rx_queue_.front();
  const std::size_t words = 3 + roundUp4(e.bytes.size()) / 2;
  std::uint16_t v = 0;
  if (rx_word_ == 0) {
    v = 0x0000;  // dummy word
  } else if (rx_word_ == 1) {
    v = e.status;
  } else if (rx_word_ == 2) {
    v = static_cast<std::uint16_t>(e.bytes.size());
  } else if (rx_word_ < words) {
    const std::size_t i = (rx_word_ - 3) * 2;
    const std::uint8_t lo = i < e.bytes.size() ? e.bytes[i] : 0;
    const std::uint8_t hi = i + 1 < e.bytes.size() ? e.bytes[i + 1] : 0;
    v = static_cast<std::uint16_t>(hi << 8 | lo);
  } else {
    violation("read past the end of the RX frame");
  }
  return v;
}

void Ksz8851Bfm::txFifoWrite(std::uint16_t value) {
  if ((regs_[reg::kTxfdpr / 2] & bits::kFdprAutoInc) == 0) {
    violation("TX FIFO write without TXFDPR auto-increment");
  }
  if (tx_word_ == 0) {
    if (tx_building_) violation("a new TX frame started over an unqueued one");
    tx_building_ = false;
    tx_build_.clear();
    tx_len_ = 0;
  } else if (tx_word_ == 1) {
    tx_len_ = value & 0x07FF;
    if (tx_len_ == 0) violation("TX byte count 0");
    tx_building_ = true;
    if (tx_queued_bytes_ + roundUp4(tx_len_) + 4 > kTxMemoryBytes) {
      violation("TX frame larger than the free TX memory (TXMIR)");
    }
  } else {
    const std::size_t limit = 2 + roundUp4(tx_len_) / 2;
    if (tx_word_ >= limit) {
      violation("write past the end of the TX frame");
    } else {
      tx_build_.push_back(static_cast<std::uint8_t>(value & 0xFF));
      tx_build_.push_back(static_cast<std::uint8_t>(value >> 8));
    }
  }
  ++tx_word_;
}

void Ksz8851Bfm::transmit(std::vector<std::uint8_t> f) {
  const std::uint16_t txcr = regs_[reg::kTxcr / 2];
  if (f.size() >= 34 && f[12] == 0x08 && f[13] == 0x00 && (f[14] >> 4) == 4) {
    const std::size_t ihl = static_cast<std::size_t>(f[14] & 0x0F) * 4;
    const std::size_t total = static_cast<std::size_t>(f[16] << 8 | f[17]);
    if (ihl >= 20 && 14 + ihl <= f.size()) {
      if ((txcr & bits::kTxcrTcgip) != 0) {
        f[24] = f[25] = 0;
        const std::uint16_t c = internetChecksum(&f[14], ihl);
        f[24] = static_cast<std::uint8_t>(c >> 8);
        f[25] = static_cast<std::uint8_t>(c);
      }
      const std::size_t l4 = 14 + ihl;
      const std::size_t l4_len = total >= ihl && 14 + total <= f.size() ? total - ihl : 0;
      const std::uint8_t proto = f[23];
      auto pseudo = [&](std::size_t len) {
        std::uint32_t s = 0;
        for (std::size_t i = 26; i < 34; i += 2)
          s += static_cast<std::uint32_t>(f[i] << 8 | f[i + 1]);
        return s + proto + static_cast<std::uint32_t>(len);
      };
      if (proto == 17 && (txcr & bits::kTxcrTcgudp) != 0 && l4_len >= 8) {
        f[l4 + 6] = f[l4 + 7] = 0;
        std::uint16_t c = internetChecksum(&f[l4], l4_len, pseudo(l4_len));
        if (c == 0) c = 0xFFFF;
        f[l4 + 6] = static_cast<std::uint8_t>(c >> 8);
        f[l4 + 7] = static_cast<std::uint8_t>(c);
      } else if (proto == 6 && (txcr & bits::kTxcrTcgtcp) != 0 && l4_len >= 20) {
        f[l4 + 16] = f[l4 + 17] = 0;
        const std::uint16_t c = internetChecksum(&f[l4], l4_len, pseudo(l4_len));
        f[l4 + 16] = static_cast<std::uint8_t>(c >> 8);
        f[l4 + 17] = static_cast<std::uint8_t>(c);
      } else if (proto == 1 && (txcr & bits::kTxcrTcgicmp) != 0 && l4_len >= 4) {
        f[l4 + 2] = f[l4 + 3] = 0;
        const std::uint16_t c = internetChecksum(&f[l4], l4_len);
        f[l4 + 2] = static_cast<std::uint8_t>(c >> 8);
        f[l4 + 3] = static_cast<std::uint8_t>(c);
      }
    }
  }
  if ((txcr & bits::kTxcrTxpe) != 0 && f.size() < 60) f.resize(60, 0);
  sent_.push_back(std::move(f));
}

void Ksz8851Bfm::onStrobeFall(bool read, const Pins& p) {
  strobe_cmd_ = p.cmd;
  strobe_sd_ = p.sd_out;
  if (first_access_ == 0) first_access_ = cycle_;
  access_ok_ = true;
  if (!rst_n_ || !ever_reset_ || cycle_ < ready_at_) {
    violation(std::string(read ? "RDn" : "WRn") + " strobe before the chip reset has completed");
    access_ok_ = false;
  }
  if (p.cs_n) {
    violation(std::string(read ? "RDn" : "WRn") + " strobe with CSn high");
    access_ok_ = false;
  }
  // Set-up: CMD (and SD for a write) must already have had these values a cycle before.
  if (prev_.cmd != p.cmd) violation("CMD changed with the strobe's falling edge (no set-up)");
  if (!read && (!prev_.sd_oe || prev_.sd_out != p.sd_out)) {
    violation("SD not set up a cycle before WRn fell");
  }
  if (!access_ok_ || !read) return;
  if (p.cmd) {
    violation("read with CMD high (command cycles are writes)");
    access_ok_ = false;
    return;
  }
  if (cmd_pending_) {
    read_is_fifo_ = false;
    read_value_ = readRegister(cmd_addr_);
  } else if ((regs_[reg::kRxqcr / 2] & bits::kRxqcrSda) != 0) {
    read_is_fifo_ = true;
    read_value_ = rxFifoRead();
  } else {
    violation("data read without a command");
    read_value_ = 0xDEAD;
    read_is_fifo_ = false;
  }
}

void Ksz8851Bfm::onStrobeRise(bool read) {
  const int low = read ? rd_low_ : wr_low_;
  if (low < timing_.min_strobe_cycles) {
    violation(std::string(read ? "RDn" : "WRn") + " low for " + std::to_string(low) +
              " cycles, under the chip's minimum");
  }
  if (!access_ok_) return;
  if (read) {
    ++data_reads_;
    if (read_is_fifo_) ++rx_word_;
    cmd_pending_ = false;
    return;
  }
  if (strobe_cmd_) {
    const std::uint16_t be = strobe_sd_ >> 12;
    if (be != 0x3 && be != 0xC) {
      violation("command with byte enables " + hex16(be) + " (16-bit access needs 0011 or 1100)");
      return;
    }
    if ((strobe_sd_ & 0x0F00) != 0) violation("command bits [11:8] not zero");
    cmd_addr_ = static_cast<std::uint8_t>((strobe_sd_ & 0xFC) | (be == 0xC ? 2 : 0));
    if (((strobe_sd_ & 0x02) != 0) != (be == 0xC)) {
      violation("command address bit 1 disagrees with the byte enables");
    }
    cmd_pending_ = true;
    return;
  }
  ++data_writes_;
  if (cmd_pending_) {
    cmd_pending_ = false;
    writeRegister(cmd_addr_, strobe_sd_);
  } else if ((regs_[reg::kRxqcr / 2] & bits::kRxqcrSda) != 0) {
    txFifoWrite(strobe_sd_);
  } else {
    violation("data write without a command");
  }
}

Drive Ksz8851Bfm::step(const Pins& p) {
  ++cycle_;
  // ---- reset ----
  if (!p.rst_n) {
    if (rst_n_) reset_low_cycles_ = 0;
    ++reset_low_cycles_;
    rst_n_ = false;
    chipReset();
  } else if (!rst_n_) {
    rst_n_ = true;
    ++reset_pulses_;
    last_reset_low_ = reset_low_cycles_;
    reset_end_ = cycle_;
    first_access_ = 0;
    if (cycle_ > 1 && reset_low_cycles_ < timing_.min_reset_cycles) {
      violation("RSTn low for " + std::to_string(reset_low_cycles_) +
                " cycles, under the chip's minimum");
    } else if (cycle_ > 1) {
      ever_reset_ = true;
    }
    ready_at_ = cycle_ + timing_.ready_after_reset_cycles;
  }

  // ---- bus ----
  if (!p.rd_n && !p.wr_n) violation("RDn and WRn low together");
  const bool rd_fall = prev_.rd_n && !p.rd_n;
  const bool wr_fall = prev_.wr_n && !p.wr_n;
  const bool rd_rise = !prev_.rd_n && p.rd_n;
  const bool wr_rise = !prev_.wr_n && p.wr_n;
  if (rd_rise) onStrobeRise(true);
  if (wr_rise) onStrobeRise(false);
  if (rd_rise || wr_rise) {
    // Hold: CMD and written data stay a cycle after the rising edge.
    if (p.cmd != strobe_cmd_) violation("CMD changed with the strobe's rising edge (no hold)");
    if (wr_rise && (!p.sd_oe || p.sd_out != strobe_sd_)) {
      violation("SD changed with WRn's rising edge (no hold)");
    }
  }
  if (rd_fall) onStrobeFall(true, p);
  if (wr_fall) onStrobeFall(false, p);
  if (!p.rd_n) {
    ++rd_low_;
    if (p.sd_oe) violation("FPGA drives SD while RDn is low (bus contention)");
  } else {
    rd_low_ = 0;
  }
  if (!p.wr_n) {
    ++wr_low_;
  } else {
    wr_low_ = 0;
  }
  if ((!p.rd_n && !rd_fall) || (!p.wr_n && !wr_fall)) {
    if (p.cmd != strobe_cmd_) violation("CMD changed while a strobe was low");
    if (!p.wr_n && p.sd_out != strobe_sd_) violation("SD changed while WRn was low");
  }
  prev_ = p;

  // ---- chip side ----
  if (metfe_ && cycle_ >= metfe_until_) metfe_ = false;
  if (rst_n_ && !tx_paused_ && !tx_queue_.empty() && cycle_ >= tx_busy_until_ &&
      (regs_[reg::kTxcr / 2] & bits::kTxcrTxe) != 0) {
    std::vector<std::uint8_t> f = std::move(tx_queue_.front());
    tx_queue_.pop_front();
    tx_queued_bytes_ -= roundUp4(f.size()) + 4;
    // 100 Mb/s: 80 ns per byte with preamble, FCS and gap, about 3.93 sysclk cycles per byte.
    const std::size_t wire_bytes = std::max<std::size_t>(f.size(), 60) + 24;
    tx_busy_until_ = cycle_ + wire_bytes * 393 / 100;
    transmit(std::move(f));
  }

  Drive d;
  if (!p.rd_n && access_ok_) {
    d.sd_in = rd_low_ >= timing_.read_valid_cycles ? read_value_
                                                   : static_cast<std::uint16_t>(0x5A5A ^ cycle_);
  } else {
    d.sd_in = p.sd_oe ? p.sd_out : 0xFFFF;  // released bus (weak pull-ups)
  }
  const std::uint16_t ier = regs_[reg::kIer / 2];
  d.irq_n = !rst_n_ || (isr_ & ier) == 0;
  return d;
}

}  // namespace petmoco::ksz8851
