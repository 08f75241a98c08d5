// SPDX-License-Identifier: MIT
// Pin-level model of the M25P16 16-Mbit SPI configuration flash (Numonyx/Micron M25P16 datasheet:
// instruction set, status register, page program, sector and bulk erase, the electronic signatures,
// deep power-down, the program/erase times). Driven with the pins' levels at each time the FPGA
// changes them (SPI mode 0: the flash samples D on C's rising edge and drives Q after its falling
// edge); it returns Q.
//
// What it checks (violations(), tests fail on any): C faster than fC (75 MHz) or, while READ data
// is shifted out, than fR (33 MHz, the 75 MHz part); S high for less than tSHSL (100 ns) between
// instructions. What it reports without failing (counters): instructions ignored because a
// program/erase cycle is in progress (only RDSR is decoded then), because WEL was clear, because S
// rose off a byte boundary or too early, or because the page is write-protected (BP bits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace petmoco::m25p16 {

inline constexpr std::size_t kSize = 2u * 1024u * 1024u;  ///< 16 Mbit
inline constexpr std::size_t kPageSize = 256;
inline constexpr std::size_t kSectorSize = 64u * 1024u;  ///< 32 sectors of 512 Kbit
inline constexpr std::uint32_t kJedecId = 0x202015;      ///< manufacturer 0x20, memory 0x20 0x15
inline constexpr std::uint8_t kResSignature = 0x14;

inline constexpr std::uint8_t kSrWip = 0x01;   ///< write in progress
inline constexpr std::uint8_t kSrWel = 0x02;   ///< write enable latch
inline constexpr std::uint8_t kSrBp = 0x1C;    ///< block protect BP2..BP0
inline constexpr std::uint8_t kSrSrwd = 0x80;  ///< status register write disable

/// Times in picoseconds. Defaults: the datasheet's typical program/erase times (tPP 0.64 ms, tSE
/// 0.6 s, tBE 13 s) and tW, tDP, tRES; tests scale them down (times, not behaviour, change).
struct Timing {
  std::uint64_t page_program_ps = 640'000'000;       ///< tPP
  std::uint64_t sector_erase_ps = 600'000'000'000;   ///< tSE
  std::uint64_t bulk_erase_ps = 13'000'000'000'000;  ///< tBE
  std::uint64_t write_status_ps = 1'300'000'000;     ///< tW
  std::uint64_t deep_power_down_ps = 3'000'000;      ///< tDP
  std::uint64_t release_power_down_ps = 3'000'000;   ///< tRES1
  std::uint64_t min_deselect_ps = 100'000;           ///< tSHSL
  std::uint64_t min_clock_period_ps = 13'334;        ///< 1 / fC, fC = 75 MHz
  std::uint64_t min_read_clock_period_ps = 30'304;   ///< 1 / fR, fR = 33 MHz
};

struct Counters {
  std::uint64_t instructions = 0;        ///< S low .. S high with at least one bit
  std::uint64_t ignored_busy = 0;        ///< not RDSR while WIP
  std::uint64_t ignored_no_wel = 0;      ///< PP, SE, BE, WRSR with WEL clear
  std::uint64_t ignored_framing = 0;     ///< S high off a byte boundary or before the last byte
  std::uint64_t ignored_protected = 0;   ///< PP/SE/BE on a protected area
  std::uint64_t ignored_power_down = 0;  ///< anything but RES in deep power-down
  std::uint64_t page_programs = 0, sector_erases = 0, bulk_erases = 0;
};

class M25p16 {
 public:
  explicit M25p16(Timing timing = {});

  /// The pins from time `t_ps` on (non-decreasing). Returns Q (true while not driven: the board
  /// pulls it up).
  bool step(std::uint64_t t_ps, bool s_n, bool c, bool d);
  bool q() const { return q_; }

  std::uint8_t statusRegister(std::uint64_t t_ps) const;
  bool busy(std::uint64_t t_ps) const { return t_ps < busy_until_ps_; }
  const std::vector<std::uint8_t>& memory() const { return mem_; }
  /// Writes bytes directly (a programmer outside the SPI bus); for setting up tests.
  void load(std::size_t addr, const std::vector<std::uint8_t>& bytes);

  const std::vector<std::string>& violations() const { return violations_; }
  const Counters& counters() const { return counters_; }

 private:
  enum class Op : std::uint8_t {
    kNone,
    kUnknown,
    kWren,
    kWrdi,
    kRdid,
    kRdsr,
    kWrsr,
    kRead,
    kFastRead,
    kPp,
    kSe,
    kBe,
    kDp,
    kRes
  };
  void onRise(std::uint64_t t_ps, bool d);
  void onFall(std::uint64_t t_ps);
  void onSelect(std::uint64_t t_ps);
  void onDeselect(std::uint64_t t_ps);
  void finishCycle(std::uint64_t t_ps);
  std::uint8_t nextOutputByte(std::uint64_t t_ps);
  bool isProtected(std::size_t addr) const;
  void violation(std::uint64_t t_ps, const std::string& what);

  Timing timing_;
  std::vector<std::uint8_t> mem_;
  std::uint8_t sr_ = 0;  ///< WEL, BP, SRWD (WIP is derived from busy_until_ps_)
  std::uint64_t busy_until_ps_ = 0;
  bool wel_clear_at_end_ = false;
  bool deep_power_down_ = false;
  std::uint64_t power_change_ps_ = 0;  ///< DP/RES takes effect at this time
  bool power_down_pending_ = false, release_pending_ = false;

  // pins
  bool s_n_ = true, c_ = false;
  bool q_ = true;
  std::uint64_t deselect_ps_ = 0;
  bool ever_selected_ = false;
  std::uint64_t last_rise_ps_ = 0;
  bool have_rise_ = false;

  // the instruction being received
  Op op_ = Op::kNone;
  int bits_ = 0;  ///< bits received since S fell
  std::uint8_t in_byte_ = 0;
  std::vector<std::uint8_t> bytes_;  ///< bytes received since S fell
  bool busy_at_select_ = false;
  bool out_active_ = false;
  std::uint8_t out_byte_ = 0;
  int out_bit_ = 0;  ///< next bit of out_byte_ to drive (7..0)
  std::uint32_t read_addr_ = 0;
  int id_index_ = 0;
  std::vector<std::uint8_t> page_;  ///< PP data, last 256 bytes

  Counters counters_;
  std::vector<std::string> violations_;
};

}  // namespace petmoco::m25p16
