// SPDX-License-Identifier: MIT
// The M25P16 model driven by a bit-banged SPI master (mode 0): signatures, status register, write
// enable, page program (wrap in the page, bits only cleared, last 256 bytes kept), sector and bulk
// erase, busy time, block protection, deep power-down, framing, and the timing checks.
#include "petmoco/m25p16/m25p16.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace petmoco::test {
namespace {

using m25p16::M25p16;

/// A mode-0 SPI master with a given SCLK half period and CS deselect time, in picoseconds.
class Spi {
 public:
  explicit Spi(M25p16& f, std::uint64_t half_ps = 20'345, std::uint64_t deselect_ps = 150'000)
      : f_(f), half_(half_ps), deselect_(deselect_ps) {
    f_.step(t_, true, false, false);
  }
  /// One instruction: sends `out`, then clocks `nread` bytes in; `extra_bits` more bits after the
  /// bytes (framing tests). Returns the bytes read.
  std::vector<std::uint8_t> xfer(const std::vector<std::uint8_t>& out, std::size_t nread = 0,
                                 int extra_bits = 0) {
    t_ += deselect_;
    f_.step(t_, false, false, false);
    t_ += half_;
    std::vector<std::uint8_t> in;
    auto bit = [&](bool d) {
      f_.step(t_, false, false, d);
      t_ += half_;
      const bool q = f_.step(t_, false, true, d);  // rising edge: the flash samples D, we sample Q
      t_ += half_;
      f_.step(t_, false, false, d);  // falling edge: the flash drives the next Q
      return q;
    };
    for (std::uint8_t b : out) {
      for (int k = 7; k >= 0; --k) bit(((b >> k) & 1) != 0);
    }
    for (std::size_t n = 0; n < nread; ++n) {
      std::uint8_t v = 0;
      for (int k = 0; k < 8; ++k) v = static_cast<std::uint8_t>(v << 1 | (bit(false) ? 1 : 0));
      in.push_back(v);
    }
    for (int k = 0; k < extra_bits; ++k) bit(true);
    t_ += half_;
    f_.step(t_, true, false, false);
    return in;
  }
  std::uint8_t rdsr() { return xfer({0x05}, 1)[0]; }
  void wren() { xfer({0x06}); }
  void wait(std::uint64_t ps) { t_ += ps; }
  void waitReady() {
    for (int i = 0; i < 1000000 && (rdsr() & m25p16::kSrWip); ++i) wait(1'000'000);
  }
  std::uint64_t now() const { return t_; }

 private:
  M25p16& f_;
  std::uint64_t half_, deselect_;
  std::uint64_t t_ = 0;
};

m25p16::Timing fast() {
  m25p16::Timing t;
  t.page_program_ps = 5'000'000;
  t.sector_erase_ps = 9'000'000;
  t.bulk_erase_ps = 13'000'000;
  t.write_status_ps = 2'000'000;
  return t;
}

TEST(M25p16, SignaturesAndStatus) {
  M25p16 f(fast());
  Spi spi(f);
  EXPECT_EQ(spi.xfer({0x9F}, 3), (std::vector<std::uint8_t>{0x20, 0x20, 0x15}));
  EXPECT_EQ(spi.xfer({0xAB, 0, 0, 0}, 2), (std::vector<std::uint8_t>{0x14, 0x14}));
  EXPECT_EQ(spi.rdsr(), 0x00);
  spi.wren();
  EXPECT_EQ(spi.rdsr(), m25p16::kSrWel);
  EXPECT_EQ(spi.xfer({0x05}, 3), (std::vector<std::uint8_t>(3, m25p16::kSrWel))) << "SR repeats";
  spi.xfer({0x04});
  EXPECT_EQ(spi.rdsr(), 0x00);
  EXPECT_TRUE(f.violations().empty());
}

TEST(M25p16, PageProgramNeedsWelWrapsInThePageAndOnlyClearsBits) {
  M25p16 f(fast());
  Spi spi(f);
  spi.xfer({0x02, 0x00, 0x01, 0xFE, 0x00});  // no WREN: ignored
  EXPECT_EQ(f.counters().ignored_no_wel, 1u);
  EXPECT_EQ(f.memory()[0x01FE], 0xFF);
  spi.wren();
  spi.xfer({0x02, 0x00, 0x01, 0xFE, 0xA1, 0xA2, 0xA3, 0xA4});  // 0x1FE, 0x1FF, then 0x100, 0x101
  EXPECT_EQ(spi.rdsr() & (m25p16::kSrWip | m25p16::kSrWel), m25p16::kSrWip | m25p16::kSrWel);
  spi.xfer({0x06});  // ignored while busy
  EXPECT_EQ(f.counters().ignored_busy, 1u);
  spi.waitReady();
  EXPECT_EQ(spi.rdsr(), 0x00) << "WEL clears at the end of the cycle";
  EXPECT_EQ(f.memory()[0x1FE], 0xA1);
  EXPECT_EQ(f.memory()[0x1FF], 0xA2);
  EXPECT_EQ(f.memory()[0x100], 0xA3);
  EXPECT_EQ(f.memory()[0x101], 0xA4);
  EXPECT_EQ(f.memory()[0x200], 0xFF);
  spi.wren();
  spi.xfer({0x02, 0x00, 0x01, 0x00, 0x5C});  // 0xA3 & 0x5C
  spi.waitReady();
  EXPECT_EQ(f.memory()[0x100], 0xA3 & 0x5C);
  // 300 bytes: the last 256 are programmed, wrapping from the addressed byte.
  std::vector<std::uint8_t> cmd = {0x02, 0x00, 0x20, 0x10};
  for (int k = 0; k < 300; ++k) cmd.push_back(static_cast<std::uint8_t>(k));
  spi.wren();
  spi.xfer(cmd);
  spi.waitReady();
  for (int k = 0; k < 256; ++k) {
    ASSERT_EQ(f.memory()[0x2000 + ((0x10 + k) % 256)], static_cast<std::uint8_t>(44 + k));
  }
  // Read back through READ, across the page end.
  EXPECT_EQ(spi.xfer({0x03, 0x00, 0x01, 0xFE}, 4),
            (std::vector<std::uint8_t>{0xA1, 0xA2, 0xFF, 0xFF}));
  EXPECT_EQ(spi.xfer({0x0B, 0x00, 0x01, 0x00, 0x00}, 2),
            (std::vector<std::uint8_t>{0xA3 & 0x5C, 0xA4}));
  EXPECT_TRUE(f.violations().empty());
}

TEST(M25p16, SectorEraseTakesItsTimeAndBulkEraseHonoursProtection) {
  M25p16 f(fast());
  f.load(0x1F0000, std::vector<std::uint8_t>(0x10000, 0x00));
  f.load(0x010000, std::vector<std::uint8_t>(0x20000, 0x00));
  Spi spi(f);
  spi.wren();
  spi.xfer({0xD8, 0x01, 0x23, 0x45});
  const std::uint64_t start = spi.now();
  spi.waitReady();
  EXPECT_GE(spi.now() - start, fast().sector_erase_ps - 1'000'000);
  EXPECT_EQ(f.memory()[0x010000], 0xFF);
  EXPECT_EQ(f.memory()[0x01FFFF], 0xFF);
  EXPECT_EQ(f.memory()[0x020000], 0x00) << "only the addressed sector";
  // BP = 001 protects the top 64 KiB: SE there and BE are ignored.
  spi.wren();
  spi.xfer({0x01, 0x04});
  spi.waitReady();
  EXPECT_EQ(spi.rdsr(), 0x04);
  spi.wren();
  spi.xfer({0xD8, 0x1F, 0x00, 0x00});
  spi.wren();
  spi.xfer({0xC7});
  EXPECT_EQ(f.counters().ignored_protected, 2u);
  EXPECT_EQ(f.memory()[0x1F0000], 0x00);
  spi.wren();
  spi.xfer({0x01, 0x00});
  spi.waitReady();
  spi.wren();
  spi.xfer({0xC7});
  spi.waitReady();
  EXPECT_EQ(f.memory()[0x1F0000], 0xFF);
  EXPECT_EQ(f.memory()[0x020000], 0xFF);
  EXPECT_EQ(f.counters().bulk_erases, 1u);
}

TEST(M25p16, FramingAndDeepPowerDown) {
  M25p16 f(fast());
  Spi spi(f);
  spi.xfer({0x06}, 0, 3);  // S high 3 bits after the byte: not executed
  EXPECT_EQ(f.counters().ignored_framing, 1u);
  EXPECT_EQ(spi.rdsr(), 0x00);
  spi.wren();
  spi.xfer({0xD8, 0x00, 0x00});  // SE one address byte short
  EXPECT_EQ(f.counters().ignored_framing, 2u);
  spi.xfer({0xB9});
  spi.wait(4'000'000);
  EXPECT_EQ(spi.xfer({0x9F}, 1)[0], 0xFF) << "no answer in deep power-down";
  EXPECT_EQ(f.counters().ignored_power_down, 1u);
  EXPECT_EQ(spi.xfer({0xAB, 0, 0, 0}, 1)[0], 0x14);
  spi.wait(4'000'000);
  EXPECT_EQ(spi.xfer({0x9F}, 3), (std::vector<std::uint8_t>{0x20, 0x20, 0x15}));
}

TEST(M25p16, TimingChecksFire) {
  {
    M25p16 f(fast());
    Spi spi(f, 20'345, 60'000);  // 60 ns deselect
    spi.rdsr();
    spi.rdsr();
    ASSERT_FALSE(f.violations().empty());
    EXPECT_NE(f.violations().front().find("tSHSL"), std::string::npos);
  }
  {
    M25p16 f(fast());
    Spi spi(f, 6'000);  // 83 MHz
    spi.rdsr();
    ASSERT_FALSE(f.violations().empty());
    EXPECT_NE(f.violations().front().find("fC"), std::string::npos);
  }
  {
    M25p16 f(fast());
    Spi spi(f, 10'000);  // 50 MHz: fine for FAST_READ, too fast for READ data
    spi.xfer({0x0B, 0, 0, 0, 0}, 4);
    EXPECT_TRUE(f.violations().empty());
    spi.xfer({0x03, 0, 0, 0}, 4);
    ASSERT_FALSE(f.violations().empty());
    EXPECT_NE(f.violations().front().find("fR"), std::string::npos);
  }
  {
    M25p16 f(fast());
    Spi spi(f);  // 24.576 MHz, the PROM interface's clock: within fR
    spi.xfer({0x03, 0, 0, 0}, 256);
    EXPECT_TRUE(f.violations().empty());
  }
}

}  // namespace
}  // namespace petmoco::test
