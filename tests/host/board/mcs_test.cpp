// SPDX-License-Identifier: MIT
// .mcs (Intel HEX as promgen -p mcs -spi writes it): records checked by hand, round trips of random
// images across 64 KiB segments, and every malformed input the reader refuses.
#include "petmoco/board/mcs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::test {
namespace {

using board::PromImage;

TEST(Mcs, RecordsAsPromgenWritesThem) {
  PromImage img;
  img.bytes = {0xFF, 0xFF, 0xFF, 0xFF, 0xAA, 0x99, 0x55, 0x66, 0x30,
               0xA1, 0x00, 0x07, 0x20, 0x00, 0x31, 0xA1, 0x09};  // the start of a Spartan-6
                                                                 // bitstream (sync word AA995566)
  const std::string mcs = board::writeMcs(img);
  // Checksums (0x100 - the sum of the record's bytes, mod 256) computed independently of the
  // writer: :02 0000 04 0000 -> 02 + 04 = 0x06 -> FA; the data record's bytes sum to 0x7D4 -> 2C;
  // :01 0010 00 09 -> 0x1A -> E6.
  EXPECT_EQ(mcs,
            ":020000040000FA\r\n"
            ":10000000FFFFFFFFAA99556630A10007200031A12C\r\n"
            ":0100100009E6\r\n"
            ":00000001FF\r\n");
}

TEST(Mcs, SegmentRecordBeforeEach64KiB) {
  PromImage img;
  img.base = 0xFFF8;
  img.bytes.assign(16, 0x11);
  const std::string mcs = board::writeMcs(img);
  // 8 bytes end segment 0, the next 8 start segment 1 (a record never crosses a segment).
  EXPECT_EQ(mcs,
            ":020000040000FA\r\n"
            ":08FFF800111111111111111179\r\n"
            ":020000040001F9\r\n"
            ":08000000111111111111111170\r\n"
            ":00000001FF\r\n");
  const PromImage back = board::readMcs(mcs);
  EXPECT_EQ(back.base, 0xFFF8u);
  EXPECT_EQ(back.bytes, img.bytes);
}

TEST(Mcs, RandomImagesRoundTrip) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 20; ++trial) {
    PromImage img;
    img.base = static_cast<std::uint32_t>(rng() % 0x30000);
    img.bytes.resize(1 + rng() % 200000);
    for (auto& b : img.bytes) b = static_cast<std::uint8_t>(rng());
    const PromImage back = board::readMcs(board::writeMcs(img));
    ASSERT_EQ(back.base, img.base);
    ASSERT_EQ(back.bytes, img.bytes);
  }
}

TEST(Mcs, GapsReadAsErasedAndLfLineEndsAreAccepted) {
  const std::string mcs =
      ":020000040000FA\n"
      ":0100000042BD\n"
      ":0100030024D8\n"
      ":00000001FF\n";
  const PromImage img = board::readMcs(mcs);
  EXPECT_EQ(img.base, 0u);
  EXPECT_EQ(img.bytes, (std::vector<std::uint8_t>{0x42, 0xFF, 0xFF, 0x24}));
}

TEST(Mcs, MalformedInputIsRefusedWithItsLine) {
  const auto refused = [](const std::string& text, const std::string& why) {
    try {
      board::readMcs(text);
    } catch (const ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << text;
  };
  refused(":0100000042BC\r\n:00000001FF\r\n", "line 1: bad checksum");
  refused("0100000042BD\r\n:00000001FF\r\n", "not an Intel HEX record");
  refused(":0200000042BD\r\n:00000001FF\r\n", "does not match");
  refused(":01000000G2BD\r\n:00000001FF\r\n", "bad hex digit");
  refused(":0100000042BD\r\n", "no end-of-file record");
  refused(":00000001FF\r\n:0100000042BD\r\n", "after the end-of-file");
  refused(":0100000042BD\r\n:0100000042BD\r\n:00000001FF\r\n", "line 2: byte written twice");
  refused(":0100000742B6\r\n:00000001FF\r\n", "unknown record type 7");
  refused(":020000040040BA\r\n:0100000042BD\r\n:020000040000FA\r\n:0100000042BD\r\n:00000001FF\r\n",
          "spans");
}

}  // namespace
}  // namespace petmoco::test
