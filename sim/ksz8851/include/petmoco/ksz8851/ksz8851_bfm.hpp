// SPDX-License-Identifier: MIT
// Pin-level bus-functional model of the Microchip KSZ8851-16MLL Ethernet controller in 16-bit
// bus mode, stepped once per FPGA sysclk cycle (49.152 MHz).
//
// What it models: the asynchronous bus (CMD=1 command cycle with address and byte enables, CMD=0
// data cycle), the registers the FPGA driver uses with their reset values and the chip id, the
// RX queue (frames the test injects, presented with the dummy word and the 4-byte status/byte-
// count header, FCS included), the TX buffer and queue (frames the driver writes are collected,
// with the TX checksum offload, padding), ISR/IER and the IRQn pin, reset (RSTn).
//
// What it checks: every breach of the chip's protocol by the driver is recorded in violations()
// with its cycle: an access before the reset has completed, a strobe shorter than the chip's
// minimum, RDn and WRn low together, CMD/SD changing while a strobe is low or without set-up or
// hold, the FPGA driving SD while RDn is low, a data cycle without a command (outside QMU DMA),
// bad byte enables, reading past an RX frame, writing past the TX frame or the TX memory, an
// enqueue of an incomplete frame. Tests assert that the list is empty.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace petmoco::ksz8851 {

/// Register addresses (16-bit registers, even addresses).
namespace reg {
inline constexpr std::uint8_t kMarl = 0x10, kMarm = 0x12, kMarh = 0x14;
inline constexpr std::uint8_t kTxcr = 0x70, kRxcr1 = 0x74, kRxcr2 = 0x76, kTxmir = 0x78;
inline constexpr std::uint8_t kRxfhsr = 0x7C, kRxfhbcr = 0x7E, kTxqcr = 0x80, kRxqcr = 0x82;
inline constexpr std::uint8_t kTxfdpr = 0x84, kRxfdpr = 0x86, kIer = 0x90, kIsr = 0x92;
inline constexpr std::uint8_t kRxfctr = 0x9C, kMahtr0 = 0xA0, kMahtr1 = 0xA2, kCider = 0xC0;
inline constexpr std::uint8_t kP1mbsr = 0xE6;
}  // namespace reg

/// Register bits used by the model.
namespace bits {
inline constexpr std::uint16_t kTxcrTxe = 0x0001, kTxcrTxpe = 0x0004, kTxcrTcgip = 0x0020;
inline constexpr std::uint16_t kTxcrTcgtcp = 0x0040, kTxcrTcgudp = 0x0080, kTxcrTcgicmp = 0x0100;
inline constexpr std::uint16_t kRxcr1Rxe = 0x0001, kRxcr1Rxue = 0x0020, kRxcr1Rxme = 0x0040;
inline constexpr std::uint16_t kRxcr1Rxbe = 0x0080, kRxcr1Rxpafma = 0x0800;
inline constexpr std::uint16_t kRxqcrRrxef = 0x0001, kRxqcrSda = 0x0008, kRxqcrAdrfe = 0x0010;
inline constexpr std::uint16_t kRxqcrRxfcte = 0x0020, kRxqcrRxfcts = 0x0400;
inline constexpr std::uint16_t kTxqcrMetfe = 0x0001;
inline constexpr std::uint16_t kFdprAutoInc = 0x4000;
inline constexpr std::uint16_t kIrqLci = 0x8000, kIrqTxi = 0x4000, kIrqRxi = 0x2000;
inline constexpr std::uint16_t kRxfhsrValid = 0x8000, kRxfhsrBroadcast = 0x0080;
inline constexpr std::uint16_t kRxfhsrMulticast = 0x0040, kRxfhsrUnicast = 0x0020;
inline constexpr std::uint16_t kRxfhsrMiiError = 0x0010, kRxfhsrTooLong = 0x0004;
inline constexpr std::uint16_t kRxfhsrRunt = 0x0002, kRxfhsrCrcError = 0x0001;
inline constexpr std::uint16_t kP1mbsrLink = 0x0004;
}  // namespace bits

/// What the FPGA drives in one cycle.
struct Pins {
  bool rst_n = false;
  bool cs_n = true;
  bool rd_n = true;
  bool wr_n = true;
  bool cmd = false;
  std::uint16_t sd_out = 0;
  bool sd_oe = false;
};

/// What the chip drives back (inputs of the FPGA at the next clock edge).
struct Drive {
  std::uint16_t sd_in = 0;
  bool irq_n = true;
};

/// Chip timing in sysclk cycles (20.345 ns).
struct Timing {
  std::uint64_t min_reset_cycles = 491'520;         ///< RSTn low >= 10 ms
  std::uint64_t ready_after_reset_cycles = 49'152;  ///< no access within 1 ms after RSTn rises
  int min_strobe_cycles = 2;                        ///< RDn/WRn low >= 40 ns
  int read_valid_cycles = 2;  ///< read data valid 32 ns after RDn falls: from the 2nd low cycle
  int tx_enqueue_cycles = 8;  ///< METFE reads 1 this long after the enqueue write
};

/// A protocol breach by the driver.
struct Violation {
  std::uint64_t cycle = 0;
  std::string what;
};

/// One register write as the chip saw it.
struct RegWrite {
  std::uint64_t cycle = 0;
  std::uint8_t addr = 0;
  std::uint16_t value = 0;
};

class Ksz8851Bfm {
 public:
  static constexpr std::size_t kTxMemoryBytes = 6144;  ///< TX frame memory (TXMIR at reset)
  static constexpr std::uint16_t kDefaultChipId = 0x8872;

  explicit Ksz8851Bfm(const Timing& timing = Timing{}, std::uint16_t chip_id = kDefaultChipId);

  /// One sysclk cycle: `pins` are the FPGA outputs after the clock edge; the result is what the
  /// chip drives for the next edge.
  Drive step(const Pins& pins);

  /// A frame arrives from the wire (destination MAC to the last payload byte, no FCS); the model
  /// appends the FCS. `error_status` adds RXFHSR error bits (CRC, runt, ...). The frame is
  /// dropped (and counted) if the receiver is off, in reset, or the MAC filter rejects it.
  void receiveFrame(const std::vector<std::uint8_t>& frame, std::uint16_t error_status = 0);
  /// A frame the chip's queue holds but marks not valid (RXFHSR[15] clear): to be released.
  void receiveInvalidFrame(const std::vector<std::uint8_t>& frame);
  /// Holds transmission (as a PAUSE from the link partner would): enqueued frames stay in the
  /// TX memory and TXMIR shrinks until resumed.
  void setTxPaused(bool paused) { tx_paused_ = paused; }
  /// Link state: sets P1MBSR[2] and raises the link-change interrupt.
  void setLink(bool up);
  /// The chip id CIDER reads (e.g. a wrong one to test the driver's retry).
  void setChipId(std::uint16_t id) { chip_id_ = id; }

  /// Frames the chip has sent (no FCS; padded to 60 bytes when TXCR.TXPE), oldest first.
  std::deque<std::vector<std::uint8_t>>& sentFrames() { return sent_; }
  const std::vector<Violation>& violations() const { return violations_; }
  const std::vector<RegWrite>& regWrites() const { return reg_writes_; }
  /// Register value as the chip holds it (the value a read would return).
  std::uint16_t reg(std::uint8_t addr) const;
  bool inReset() const { return !rst_n_; }
  std::size_t rxQueued() const { return rx_queue_.size(); }
  std::size_t rxDropped() const { return rx_dropped_; }
  /// Frames released unread with RXQCR.RRXEF.
  std::size_t rxReleased() const { return rx_released_; }
  std::uint64_t resetPulses() const { return reset_pulses_; }
  /// Length of the last completed RSTn low pulse, in cycles.
  std::uint64_t lastResetLowCycles() const { return last_reset_low_; }
  /// Cycle of the first strobe after the last reset (0: none yet).
  std::uint64_t firstAccessCycle() const { return first_access_; }
  /// Cycle at which the last reset pulse ended.
  std::uint64_t resetEndCycle() const { return reset_end_; }
  std::uint64_t cycle() const { return cycle_; }
  std::uint64_t dataReads() const { return data_reads_; }
  std::uint64_t dataWrites() const { return data_writes_; }

 private:
  struct RxEntry {
    std::vector<std::uint8_t> bytes;  // frame + FCS
    std::uint16_t status = 0;
  };

  void violation(const std::string& what);
  void chipReset();
  void onStrobeFall(bool read, const Pins& p);
  void onStrobeRise(bool read);
  std::uint16_t readRegister(std::uint8_t addr);
  void writeRegister(std::uint8_t addr, std::uint16_t value);
  std::uint16_t rxFifoRead();
  void txFifoWrite(std::uint16_t value);
  void transmit(std::vector<std::uint8_t> frame);
  bool macAccepts(const std::vector<std::uint8_t>& frame) const;
  std::size_t txFree() const;

  Timing timing_;
  std::uint16_t chip_id_;
  std::uint64_t cycle_ = 0;

  // reset
  bool rst_n_ = false;
  bool ever_reset_ = false;
  std::uint64_t reset_low_cycles_ = 0;
  std::uint64_t ready_at_ = 0;
  std::uint64_t reset_pulses_ = 0;
  std::uint64_t last_reset_low_ = 0;
  std::uint64_t first_access_ = 0;
  std::uint64_t reset_end_ = 0;

  // bus
  Pins prev_;
  int rd_low_ = 0, wr_low_ = 0;
  bool strobe_cmd_ = false;
  std::uint16_t strobe_sd_ = 0;
  std::uint16_t read_value_ = 0;
  bool read_is_fifo_ = false;
  bool cmd_pending_ = false;
  std::uint8_t cmd_addr_ = 0;
  bool access_ok_ = false;
  std::uint64_t data_reads_ = 0, data_writes_ = 0;

  // registers
  std::uint16_t regs_[128] = {};  // plain storage by addr/2
  std::uint16_t isr_ = 0;
  bool link_ = true;
  std::uint64_t metfe_until_ = 0;
  bool metfe_ = false;

  // RX
  std::deque<RxEntry> rx_queue_;
  std::size_t rx_word_ = 0;  // words read of the head frame in this DMA (0 = dummy next)
  std::size_t rx_dropped_ = 0;

  // TX
  std::vector<std::uint8_t> tx_build_;
  std::size_t tx_word_ = 0;
  std::size_t tx_len_ = 0;
  bool tx_building_ = false;
  std::deque<std::vector<std::uint8_t>> tx_queue_;  // enqueued, waiting for the wire
  std::size_t tx_queued_bytes_ = 0;
  std::uint64_t tx_busy_until_ = 0;
  bool tx_paused_ = false;
  std::size_t rx_released_ = 0;
  std::deque<std::vector<std::uint8_t>> sent_;

  std::vector<Violation> violations_;
  std::vector<RegWrite> reg_writes_;
};

}  // namespace petmoco::ksz8851
