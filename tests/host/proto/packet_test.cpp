// SPDX-License-Identifier: MIT
// Codec tests: golden datagrams, round trips and every malformed-input class of petmoco::proto.
//
// The golden byte vectors were written from the wire tables of docs/protocol.md (the stock host's
// EthUdpPort) (field by field), with the CRCs computed independently by the dVRK host's own
// algorithm (zlib CRC-32 over bit-reversed bytes, result bit-reversed; Python binascii), not by the
// codec under test.
#include "petmoco/proto/packet.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "petmoco/proto/crc.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::proto {
namespace {

using Bytes = std::vector<std::uint8_t>;

// QREAD node 0, TL 1, address 4 (hardware version), generation 0, flags 0.
const Bytes kGoldenQuadRead = {0x00, 0x00, 0xFF, 0xC0, 0x04, 0x40, 0xFF, 0xD0, 0x00,
                               0x00, 0x00, 0x00, 0x00, 0x04, 0x91, 0x11, 0xE5, 0x55};
// QWRITE broadcast node 0x3F, TL 2, address 11 (IP), value 0x0100007F, flags NOFORWARD.
const Bytes kGoldenQuadWrite = {0x01, 0x00, 0xFF, 0xFF, 0x08, 0x00, 0xFF, 0xD0, 0x00, 0x00, 0x00,
                                0x00, 0x00, 0x0B, 0x01, 0x00, 0x00, 0x7F, 0x3C, 0xE2, 0x5D, 0x0D};
// BREAD node 0, TL 63, address 0, 240 bytes, generation 5.
const Bytes kGoldenBlockRead = {0x00, 0x05, 0xFF, 0xC0, 0xFC, 0x50, 0xFF, 0xD0, 0x00, 0x00, 0x00,
                                0x00, 0x00, 0x00, 0x00, 0xF0, 0x00, 0x00, 0xC1, 0xFC, 0x73, 0x94};
// BWRITE node 0, TL 3, address 0, data 0x80001234 0x8000ABCD 0x00050005.
const Bytes kGoldenBlockWrite = {0x00, 0x00, 0xFF, 0xC0, 0x0C, 0x10, 0xFF, 0xD0, 0x00, 0x00,
                                 0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x00, 0x00, 0xC9, 0x39,
                                 0x8C, 0x0C, 0x80, 0x00, 0x12, 0x34, 0x80, 0x00, 0xAB, 0xCD,
                                 0x00, 0x05, 0x00, 0x05, 0xB5, 0xBD, 0x12, 0xFB};
// QREAD node 2, TL 10, 48-bit address 0x1234'00000015.
const Bytes kGoldenQuadReadHigh = {0x00, 0x00, 0xFF, 0xC2, 0x28, 0x40, 0xFF, 0xD0, 0x12,
                                   0x34, 0x00, 0x00, 0x00, 0x15, 0x4C, 0x4F, 0x75, 0x98};
// QRESPONSE from node 0 to 0xFFD0, TL 1, data "DQLA", header CRC, extra 00 01 02 03 0123 0456.
const Bytes kGoldenQuadResponse = {0xFF, 0xD0, 0x04, 0x60, 0xFF, 0xC0, 0x00, 0x00, 0x00, 0x00,
                                   0x00, 0x00, 0x44, 0x51, 0x4C, 0x41, 0xC1, 0xD4, 0xD8, 0xAF,
                                   0x00, 0x01, 0x02, 0x03, 0x01, 0x23, 0x04, 0x56};
// BRESPONSE from node 1, TL 7, 8 bytes 0x11223344 0x55667788, CRCs, extra 02 07 00 09 0010 0020.
const Bytes kGoldenBlockResponse = {0xFF, 0xD0, 0x1C, 0x70, 0xFF, 0xC1, 0x00, 0x00, 0x00, 0x00,
                                    0x00, 0x00, 0x00, 0x08, 0x00, 0x00, 0xA3, 0xC0, 0xD6, 0x99,
                                    0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x25, 0x40,
                                    0x4A, 0x32, 0x02, 0x07, 0x00, 0x09, 0x00, 0x10, 0x00, 0x20};

// Every reply field away from its default (CRCs by Python binascii as above): QRESPONSE to 0xFFD3,
// TL 0x2B, from bus 0x2AA node 5 with rcode 0xA, data 0xCAFEF00D, extra 0F 81 7E C3 BEEF F00D.
const Bytes kGoldenQuadResponseFields = {0xFF, 0xD3, 0xAC, 0x60, 0xAA, 0x85, 0xA0, 0x00, 0x00, 0x00,
                                         0x00, 0x00, 0xCA, 0xFE, 0xF0, 0x0D, 0x30, 0x90, 0x3C, 0x31,
                                         0x0F, 0x81, 0x7E, 0xC3, 0xBE, 0xEF, 0xF0, 0x0D};
// BRESPONSE to 0xFFD1, TL 0x15, from node 0x3E with rcode 6, 4 bytes 0xDEADBEEF, extra 04 3C 01 00
// 0001 FFFF.
const Bytes kGoldenBlockResponseFields = {0xFF, 0xD1, 0x54, 0x70, 0xFF, 0xFE, 0x60, 0x00, 0x00,
                                          0x00, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0xC3, 0xD6,
                                          0x39, 0x5F, 0xDE, 0xAD, 0xBE, 0xEF, 0x7E, 0x25, 0xE5,
                                          0xE7, 0x04, 0x3C, 0x01, 0x00, 0x00, 0x01, 0xFF, 0xFF};

Bytes encoded(const std::uint8_t* buf, const EncodeResult& r) { return Bytes(buf, buf + r.size); }

// The dVRK host's CRC written bit by bit (reflected CRC-32 over bit-reversed bytes, result
// bit-reversed), as an independent reference for the table-driven MSB-first implementation.
std::uint8_t reverse8(std::uint8_t b) {
  std::uint8_t r = 0;
  for (int i = 0; i < 8; ++i) r = static_cast<std::uint8_t>(r | (((b >> i) & 1) << (7 - i)));
  return r;
}
std::uint32_t reverse32(std::uint32_t v) {
  std::uint32_t r = 0;
  for (int i = 0; i < 32; ++i) r |= ((v >> i) & 1u) << (31 - i);
  return r;
}
std::uint32_t dvrkCrcBitwise(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= reverse8(p[i]);
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : (crc >> 1);
  }
  return reverse32(crc ^ 0xFFFFFFFFu);
}

TEST(Crc1394, MatchesCrc32Bzip2CheckValue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc1394(check, sizeof(check)), 0xFC891918u);
  EXPECT_EQ(crc1394(check, 0), 0x00000000u);
}

TEST(Crc1394, MatchesBitwiseDvrkAlgorithmOnRandomData) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes data(rng() % 300);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(crc1394(data.data(), data.size()), dvrkCrcBitwise(data.data(), data.size()));
  }
}

TEST(RequestEncode, QuadReadMatchesGoldenBytes) {
  std::uint8_t buf[64];
  RequestHeader h;
  h.node = 0;
  h.tl = 1;
  h.address = 4;
  const EncodeResult r = encodeQuadRead(buf, sizeof(buf), h);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 18u);
  EXPECT_EQ(encoded(buf, r), kGoldenQuadRead);
}

TEST(RequestEncode, QuadReadCarriesHighAddressBitsInQuadlet1) {
  std::uint8_t buf[64];
  RequestHeader h;
  h.node = 2;
  h.tl = 10;
  h.address = 0x123400000015ull;
  const EncodeResult r = encodeQuadRead(buf, sizeof(buf), h);
  ASSERT_TRUE(r);
  EXPECT_EQ(encoded(buf, r), kGoldenQuadReadHigh);
}

TEST(RequestEncode, QuadWriteMatchesGoldenBytes) {
  std::uint8_t buf[64];
  RequestHeader h;
  h.fw_flags = kFwCtrlNoForward;
  h.node = kBroadcastNode;
  h.tl = 2;
  h.address = board_reg::kIpAddr;
  const EncodeResult r = encodeQuadWrite(buf, sizeof(buf), h, 0x0100007F);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 22u);
  EXPECT_EQ(encoded(buf, r), kGoldenQuadWrite);
}

TEST(RequestEncode, BlockReadMatchesGoldenBytes) {
  std::uint8_t buf[64];
  RequestHeader h;
  h.bus_generation = 5;
  h.node = 0;
  h.tl = 63;
  h.address = 0;
  const EncodeResult r = encodeBlockRead(buf, sizeof(buf), h, 240);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 22u);
  EXPECT_EQ(encoded(buf, r), kGoldenBlockRead);
}

TEST(RequestEncode, BlockWriteMatchesGoldenBytesFromQuadletsAndFromBytes) {
  std::uint8_t buf[64];
  RequestHeader h;
  h.tl = 3;
  const std::uint32_t quads[] = {0x80001234, 0x8000ABCD, 0x00050005};
  const EncodeResult r = encodeBlockWriteQuadlets(buf, sizeof(buf), h, quads, 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 2u + 20u + 12u + 4u);
  EXPECT_EQ(encoded(buf, r), kGoldenBlockWrite);

  std::uint8_t buf2[64];
  const EncodeResult r2 =
      encodeBlockWrite(buf2, sizeof(buf2), h, kGoldenBlockWrite.data() + 22, 12);
  ASSERT_TRUE(r2);
  EXPECT_EQ(encoded(buf2, r2), kGoldenBlockWrite);
}

TEST(RequestEncode, RejectsBadArgumentsAndSmallBuffers) {
  std::uint8_t buf[64];
  RequestHeader h;
  EXPECT_EQ(encodeQuadRead(buf, 17, h).error, CodecError::kBufferTooSmall);
  EXPECT_EQ(encodeQuadWrite(buf, 21, h, 0).error, CodecError::kBufferTooSmall);
  EXPECT_EQ(encodeBlockRead(buf, 21, h, 4).error, CodecError::kBufferTooSmall);
  const std::uint32_t q[16] = {};
  EXPECT_EQ(encodeBlockWriteQuadlets(buf, 26 + 63, h, q, 16).error, CodecError::kBufferTooSmall);
  EXPECT_EQ(encodeBlockRead(buf, sizeof(buf), h, 0).error, CodecError::kBadArgument);
  EXPECT_EQ(encodeBlockRead(buf, sizeof(buf), h, 6).error, CodecError::kBadArgument);
  EXPECT_EQ(encodeBlockRead(buf, sizeof(buf), h, kMaxBlockBytes + 4).error,
            CodecError::kBadArgument);
  RequestHeader bad = h;
  bad.node = 64;
  EXPECT_EQ(encodeQuadRead(buf, sizeof(buf), bad).error, CodecError::kBadArgument);
  bad = h;
  bad.tl = 64;
  EXPECT_EQ(encodeQuadRead(buf, sizeof(buf), bad).error, CodecError::kBadArgument);
  bad = h;
  bad.address = 1ull << 48;
  EXPECT_EQ(encodeQuadRead(buf, sizeof(buf), bad).error, CodecError::kBadArgument);
  EXPECT_EQ(encodeQuadRead(buf, 17, h).size, 0u);
  // A quadlet count whose byte size would overflow is refused, not wrapped.
  const std::size_t huge = (static_cast<std::size_t>(-1) / 4) + 2;
  EXPECT_EQ(encodeBlockWriteQuadlets(buf, sizeof(buf), h, q, huge).error, CodecError::kBadArgument);
}

TEST(RequestEncode, BlockLengthLimitsAreInclusive) {
  // 4 bytes and kMaxBlockBytes are the smallest and largest blocks; one quadlet beyond either is
  // refused.
  std::uint8_t buf[64];
  const RequestHeader h;
  EXPECT_TRUE(encodeBlockRead(buf, sizeof(buf), h, 4));
  EXPECT_TRUE(encodeBlockRead(buf, sizeof(buf), h, kMaxBlockBytes));
  EXPECT_EQ(encodeBlockRead(buf, sizeof(buf), h, 0).error, CodecError::kBadArgument);
  EXPECT_EQ(encodeBlockRead(buf, sizeof(buf), h, kMaxBlockBytes + 4).error,
            CodecError::kBadArgument);
}

TEST(RequestDecode, GoldenQuadWriteGivesItsFields) {
  Request req;
  ASSERT_EQ(decodeRequest(kGoldenQuadWrite.data(), kGoldenQuadWrite.size(), req), CodecError::kOk);
  EXPECT_EQ(req.tcode, Tcode::kQuadWrite);
  EXPECT_EQ(req.header.fw_flags, kFwCtrlNoForward);
  EXPECT_EQ(req.header.bus_generation, 0);
  EXPECT_EQ(req.header.node, kBroadcastNode);
  EXPECT_EQ(req.header.tl, 2);
  EXPECT_EQ(req.header.address, 11u);
  EXPECT_EQ(req.dest_bus, 0x3FF);
  EXPECT_EQ(req.source_id, 0xFFD0);
  EXPECT_EQ(req.quadlet, 0x0100007Fu);
  EXPECT_EQ(req.header_crc, 0x3CE25D0Du);
  EXPECT_TRUE(req.header_crc_ok);
}

TEST(RequestDecode, GoldenBlockRequestsGiveTheirFields) {
  Request req;
  ASSERT_EQ(decodeRequest(kGoldenBlockRead.data(), kGoldenBlockRead.size(), req), CodecError::kOk);
  EXPECT_EQ(req.tcode, Tcode::kBlockRead);
  EXPECT_EQ(req.header.bus_generation, 5);
  EXPECT_EQ(req.header.tl, 63);
  EXPECT_EQ(req.length, 240);
  EXPECT_TRUE(req.header_crc_ok);

  ASSERT_EQ(decodeRequest(kGoldenBlockWrite.data(), kGoldenBlockWrite.size(), req),
            CodecError::kOk);
  EXPECT_EQ(req.tcode, Tcode::kBlockWrite);
  EXPECT_EQ(req.length, 12);
  ASSERT_NE(req.data, nullptr);
  EXPECT_EQ(loadBe32(req.data + 4), 0x8000ABCDu);
  EXPECT_TRUE(req.header_crc_ok);
  EXPECT_TRUE(req.data_crc_ok);
  EXPECT_EQ(req.data_crc, 0xB5BD12FBu);
}

TEST(RequestDecode, ReportsButAcceptsWrongCrcLikeARev7Board) {
  Bytes b = kGoldenQuadRead;
  b[17] ^= 0x01;
  Request req;
  ASSERT_EQ(decodeRequest(b.data(), b.size(), req), CodecError::kOk);
  EXPECT_FALSE(req.header_crc_ok);
  Bytes w = kGoldenBlockWrite;
  w[25] ^= 0x80;  // a data byte
  ASSERT_EQ(decodeRequest(w.data(), w.size(), req), CodecError::kOk);
  EXPECT_TRUE(req.header_crc_ok);
  EXPECT_FALSE(req.data_crc_ok);
}

TEST(RequestDecode, EveryMalformedClassGivesItsError) {
  Request req;
  EXPECT_EQ(decodeRequest(nullptr, 0, req), CodecError::kTooShort);
  EXPECT_EQ(decodeRequest(kGoldenQuadRead.data(), 17, req), CodecError::kTooShort);
  // A QREAD with one byte too many.
  Bytes longer = kGoldenQuadRead;
  longer.push_back(0);
  EXPECT_EQ(decodeRequest(longer.data(), longer.size(), req), CodecError::kBadLength);
  // QWRITE cut to 20 bytes.
  EXPECT_EQ(decodeRequest(kGoldenQuadWrite.data(), 20, req), CodecError::kTooShort);
  // BREAD with 23 bytes.
  Bytes bread = kGoldenBlockRead;
  bread.push_back(0);
  EXPECT_EQ(decodeRequest(bread.data(), bread.size(), req), CodecError::kBadLength);
  // BWRITE missing its data CRC, and with a byte extra.
  EXPECT_EQ(decodeRequest(kGoldenBlockWrite.data(), kGoldenBlockWrite.size() - 4, req),
            CodecError::kTooShort);
  Bytes bwrite = kGoldenBlockWrite;
  bwrite.push_back(0);
  EXPECT_EQ(decodeRequest(bwrite.data(), bwrite.size(), req), CodecError::kBadLength);
  // tcodes a board never receives: 2 (write response), 6 (quad response), 0xA.
  for (int tcode : {0x2, 0x6, 0xA}) {
    Bytes b = kGoldenQuadRead;
    b[5] = static_cast<std::uint8_t>((b[5] & 0x0F) | (tcode << 4));
    EXPECT_EQ(decodeRequest(b.data(), b.size(), req), CodecError::kBadTcode) << tcode;
  }
  // Destination bus 0x3FE instead of 0x3FF.
  Bytes bus = kGoldenQuadRead;
  bus[3] = 0x80;  // q0 = 0xFF80_0440: bus = 0x3FE, node 0
  EXPECT_EQ(decodeRequest(bus.data(), bus.size(), req), CodecError::kBadDestBus);
  // Block length 0, not a multiple of 4, and larger than the board's memory.
  for (std::uint32_t len : {0u, 6u, 4096u}) {
    Bytes b = kGoldenBlockRead;
    storeBe32(b.data() + 14, len << 16);
    EXPECT_EQ(decodeRequest(b.data(), b.size(), req), CodecError::kBadBlockLength) << len;
  }
}

TEST(RequestDecode, RoundTripsRandomHeaders) {
  std::mt19937_64 rng(11);
  std::uint8_t buf[kMaxDatagramSize];
  std::uint32_t quads[64];
  for (int trial = 0; trial < 500; ++trial) {
    RequestHeader h;
    h.fw_flags = static_cast<std::uint8_t>(rng() & 1);
    h.bus_generation = static_cast<std::uint8_t>(rng());
    h.node = static_cast<std::uint8_t>(rng() % 64);
    h.tl = static_cast<std::uint8_t>(rng() % 64);
    h.address = rng() & 0xFFFFFFFFFFFFull;
    const std::size_t nq = 1 + rng() % 64;
    for (std::size_t i = 0; i < nq; ++i) quads[i] = static_cast<std::uint32_t>(rng());
    const int kind = static_cast<int>(rng() % 4);
    EncodeResult r;
    const std::uint32_t value = static_cast<std::uint32_t>(rng());
    switch (kind) {
      case 0:
        r = encodeQuadRead(buf, sizeof(buf), h);
        break;
      case 1:
        r = encodeQuadWrite(buf, sizeof(buf), h, value);
        break;
      case 2:
        r = encodeBlockRead(buf, sizeof(buf), h, 4 * nq);
        break;
      default:
        r = encodeBlockWriteQuadlets(buf, sizeof(buf), h, quads, nq);
        break;
    }
    ASSERT_TRUE(r);
    Request req;
    ASSERT_EQ(decodeRequest(buf, r.size, req), CodecError::kOk);
    EXPECT_EQ(req.header.fw_flags, h.fw_flags);
    EXPECT_EQ(req.header.bus_generation, h.bus_generation);
    EXPECT_EQ(req.header.node, h.node);
    EXPECT_EQ(req.header.tl, h.tl);
    EXPECT_EQ(req.header.address, h.address);
    EXPECT_TRUE(req.header_crc_ok);
    if (kind == 1) {
      EXPECT_EQ(req.quadlet, value);
    }
    if (kind >= 2) {
      EXPECT_EQ(req.length, 4 * nq);
    }
    if (kind == 3) {
      EXPECT_TRUE(req.data_crc_ok);
      for (std::size_t i = 0; i < nq; ++i) EXPECT_EQ(loadBe32(req.data + 4 * i), quads[i]);
    }
  }
}

TEST(ReplyEncode, QuadResponseMatchesGoldenBytes) {
  std::uint8_t buf[64];
  ReplyHeader h;
  h.tl = 1;
  h.source_node = 0;
  ExtraData extra{0x00, 0x01, 0x02, 0x03, 0x0123, 0x0456};
  const EncodeResult r = encodeQuadResponse(buf, sizeof(buf), h, kHardwareVersionDqla, extra);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 28u);
  EXPECT_EQ(encoded(buf, r), kGoldenQuadResponse);
}

TEST(ReplyEncode, BlockResponseMatchesGoldenBytes) {
  std::uint8_t buf[64];
  ReplyHeader h;
  h.tl = 7;
  h.source_node = 1;
  ExtraData extra{0x02, 0x07, 0x00, 0x09, 0x0010, 0x0020};
  const std::uint32_t q[] = {0x11223344, 0x55667788};
  const EncodeResult r = encodeBlockResponseQuadlets(buf, sizeof(buf), h, q, 2, extra);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 8u + 32u);
  EXPECT_EQ(encoded(buf, r), kGoldenBlockResponse);
}

TEST(ReplyEncode, ZeroCrcFillWritesZerosLikeRev7Firmware) {
  std::uint8_t buf[64];
  ReplyHeader h;
  h.tl = 7;
  h.source_node = 1;
  const std::uint32_t q[] = {0x11223344, 0x55667788};
  const EncodeResult r =
      encodeBlockResponseQuadlets(buf, sizeof(buf), h, q, 2, ExtraData{}, CrcFill::kZero);
  ASSERT_TRUE(r);
  EXPECT_EQ(loadBe32(buf + 16), 0u);
  EXPECT_EQ(loadBe32(buf + 28), 0u);
  Reply reply;
  ASSERT_EQ(decodeReply(buf, r.size, reply), CodecError::kOk);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kIgnore), CodecError::kOk);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kCheckNonZero), CodecError::kOk);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kRequire), CodecError::kBadHeaderCrc);
}

TEST(ReplyEncode, ExtraOnlyIsEightBytes) {
  std::uint8_t buf[16];
  ExtraData extra{kExtraBusReset | kExtraPacketDropped, 9, 0, 0, 0x1234, 0xABCD};
  const EncodeResult r = encodeExtraOnlyResponse(buf, sizeof(buf), extra);
  ASSERT_TRUE(r);
  EXPECT_EQ(encoded(buf, r), (Bytes{0x03, 0x09, 0x00, 0x00, 0x12, 0x34, 0xAB, 0xCD}));
  EXPECT_EQ(encodeExtraOnlyResponse(buf, 7, extra).error, CodecError::kBufferTooSmall);
}

TEST(ReplyEncode, ReplyHeaderForEchoesLabelAndRequester) {
  Request req;
  ASSERT_EQ(decodeRequest(kGoldenQuadRead.data(), kGoldenQuadRead.size(), req), CodecError::kOk);
  const ReplyHeader h = replyHeaderFor(req, 5);
  EXPECT_EQ(h.tl, 1);
  EXPECT_EQ(h.dest_id, 0xFFD0);
  EXPECT_EQ(h.source_node, 5);
  EXPECT_EQ(h.rcode, 0);
}

TEST(ReplyDecode, GoldenQuadResponseGivesItsFields) {
  Reply reply;
  ASSERT_EQ(decodeReply(kGoldenQuadResponse.data(), kGoldenQuadResponse.size(), reply),
            CodecError::kOk);
  EXPECT_EQ(reply.kind, ReplyKind::kQuadlet);
  EXPECT_EQ(reply.tcode, Tcode::kQuadResponse);
  EXPECT_EQ(reply.header.tl, 1);
  EXPECT_EQ(reply.header.dest_id, 0xFFD0);
  EXPECT_EQ(reply.header.source_node, 0);
  EXPECT_EQ(reply.header.source_bus, 0x3FF);
  EXPECT_EQ(reply.quadlet, 0x44514C41u);
  EXPECT_TRUE(reply.header_crc_ok);
  EXPECT_EQ(reply.extra.flags, 0x00);
  EXPECT_EQ(reply.extra.bus_generation, 0x01);
  EXPECT_EQ(reply.extra.num_state_invalid, 0x02);
  EXPECT_EQ(reply.extra.num_packet_error, 0x03);
  EXPECT_EQ(reply.extra.receive_ticks, 0x0123);
  EXPECT_EQ(reply.extra.total_ticks, 0x0456);
}

TEST(ReplyDecode, GoldenBlockResponseGivesItsFields) {
  Reply reply;
  ASSERT_EQ(decodeReply(kGoldenBlockResponse.data(), kGoldenBlockResponse.size(), reply),
            CodecError::kOk);
  EXPECT_EQ(reply.kind, ReplyKind::kBlock);
  EXPECT_EQ(reply.header.tl, 7);
  EXPECT_EQ(reply.header.source_node, 1);
  EXPECT_EQ(reply.length, 8);
  EXPECT_EQ(loadBe32(reply.data), 0x11223344u);
  EXPECT_EQ(loadBe32(reply.data + 4), 0x55667788u);
  EXPECT_TRUE(reply.header_crc_ok);
  EXPECT_TRUE(reply.data_crc_ok);
  EXPECT_EQ(reply.extra.flags, kExtraPacketDropped);
  EXPECT_EQ(reply.extra.bus_generation, 7);
  EXPECT_EQ(reply.extra.num_packet_error, 9);
  EXPECT_EQ(reply.extra.receive_ticks, 0x10);
  EXPECT_EQ(reply.extra.total_ticks, 0x20);
}

TEST(ReplyDecode, GoldenRepliesGiveEveryFieldAwayFromItsDefault) {
  Reply reply;
  ASSERT_EQ(decodeReply(kGoldenQuadResponseFields.data(), kGoldenQuadResponseFields.size(), reply),
            CodecError::kOk);
  EXPECT_EQ(reply.kind, ReplyKind::kQuadlet);
  EXPECT_EQ(reply.header.dest_id, 0xFFD3);
  EXPECT_EQ(reply.header.tl, 0x2B);
  EXPECT_EQ(reply.header.source_bus, 0x2AA);
  EXPECT_EQ(reply.header.source_node, 5);
  EXPECT_EQ(reply.header.rcode, 0xA);
  EXPECT_EQ(reply.quadlet, 0xCAFEF00Du);
  EXPECT_EQ(reply.header_crc, 0x30903C31u);
  EXPECT_TRUE(reply.header_crc_ok);
  EXPECT_EQ(reply.extra.flags,
            kExtraBusReset | kExtraPacketDropped | kExtraInternalError | kExtraSummaryError);
  EXPECT_EQ(reply.extra.bus_generation, 0x81);
  EXPECT_EQ(reply.extra.num_state_invalid, 0x7E);
  EXPECT_EQ(reply.extra.num_packet_error, 0xC3);
  EXPECT_EQ(reply.extra.receive_ticks, 0xBEEF);
  EXPECT_EQ(reply.extra.total_ticks, 0xF00D);

  ASSERT_EQ(
      decodeReply(kGoldenBlockResponseFields.data(), kGoldenBlockResponseFields.size(), reply),
      CodecError::kOk);
  EXPECT_EQ(reply.kind, ReplyKind::kBlock);
  EXPECT_EQ(reply.tcode, Tcode::kBlockResponse);
  EXPECT_EQ(reply.header.dest_id, 0xFFD1);
  EXPECT_EQ(reply.header.tl, 0x15);
  EXPECT_EQ(reply.header.source_bus, 0x3FF);
  EXPECT_EQ(reply.header.source_node, 0x3E);
  EXPECT_EQ(reply.header.rcode, 6);
  EXPECT_EQ(reply.length, 4);
  EXPECT_EQ(loadBe32(reply.data), 0xDEADBEEFu);
  EXPECT_EQ(reply.header_crc, 0xC3D6395Fu);
  EXPECT_EQ(reply.data_crc, 0x7E25E5E7u);
  EXPECT_TRUE(reply.header_crc_ok);
  EXPECT_TRUE(reply.data_crc_ok);
  EXPECT_EQ(reply.extra.flags, kExtraInternalError);
  EXPECT_EQ(reply.extra.bus_generation, 0x3C);
  EXPECT_EQ(reply.extra.num_state_invalid, 0x01);
  EXPECT_EQ(reply.extra.num_packet_error, 0x00);
  EXPECT_EQ(reply.extra.receive_ticks, 0x0001);
  EXPECT_EQ(reply.extra.total_ticks, 0xFFFF);
}

TEST(ReplyEncode, EveryHeaderFieldAwayFromItsDefaultMatchesGoldenBytes) {
  std::uint8_t buf[64];
  ReplyHeader h;
  h.dest_id = 0xFFD3;
  h.tl = 0x2B;
  h.source_bus = 0x2AA;
  h.source_node = 5;
  h.rcode = 0xA;
  const ExtraData extra{0x0F, 0x81, 0x7E, 0xC3, 0xBEEF, 0xF00D};
  EncodeResult r = encodeQuadResponse(buf, sizeof(buf), h, 0xCAFEF00Du, extra);
  ASSERT_TRUE(r);
  EXPECT_EQ(encoded(buf, r), kGoldenQuadResponseFields);
  ReplyHeader hb;
  hb.dest_id = 0xFFD1;
  hb.tl = 0x15;
  hb.source_node = 0x3E;
  hb.rcode = 6;
  const std::uint32_t q[] = {0xDEADBEEF};
  r = encodeBlockResponseQuadlets(buf, sizeof(buf), hb, q, 1,
                                  ExtraData{kExtraInternalError, 0x3C, 0x01, 0x00, 0x0001, 0xFFFF});
  ASSERT_TRUE(r);
  EXPECT_EQ(encoded(buf, r), kGoldenBlockResponseFields);
}

TEST(ReplyDecode, EightBytesIsExtraDataOnly) {
  const Bytes b = {0x01, 0x04, 0, 0, 0, 0, 0, 0};
  Reply reply;
  ASSERT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kOk);
  EXPECT_EQ(reply.kind, ReplyKind::kExtraOnly);
  EXPECT_EQ(reply.extra.flags, kExtraBusReset);
  EXPECT_EQ(reply.extra.bus_generation, 4);
  EXPECT_EQ(matchReply(reply, ReplyExpectation{}), CodecError::kExtraDataOnly);
}

TEST(ReplyDecode, EveryMalformedClassGivesItsError) {
  Reply reply;
  EXPECT_EQ(decodeReply(nullptr, 0, reply), CodecError::kTooShort);
  EXPECT_EQ(decodeReply(kGoldenQuadResponse.data(), 7, reply), CodecError::kTooShort);
  EXPECT_EQ(decodeReply(kGoldenQuadResponse.data(), 9, reply), CodecError::kTooShort);
  EXPECT_EQ(decodeReply(kGoldenQuadResponse.data(), 27, reply), CodecError::kTooShort);
  Bytes q = kGoldenQuadResponse;
  q.push_back(0);  // 29 bytes: the stock host would truncate; we refuse
  EXPECT_EQ(decodeReply(q.data(), q.size(), reply), CodecError::kBadLength);
  // Request tcodes (4, 0) and a write response (2) in a reply.
  for (int tcode : {0x4, 0x0, 0x2}) {
    Bytes b = kGoldenQuadResponse;
    b[3] = static_cast<std::uint8_t>((b[3] & 0x0F) | (tcode << 4));
    EXPECT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kBadTcode) << tcode;
  }
  // Block response whose length field says 12 but carries 8 bytes, and one saying 4.
  Bytes b = kGoldenBlockResponse;
  b[13] = 12;
  EXPECT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kTooShort);
  b[13] = 4;
  EXPECT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kBadLength);
  b[13] = 7;
  EXPECT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kBadBlockLength);
  b[12] = 0;
  b[13] = 0;
  EXPECT_EQ(decodeReply(b.data(), b.size(), reply), CodecError::kBadBlockLength);
}

TEST(ReplyCrc, PolicyDecidesWhatABadCrcMeans) {
  Bytes header_bad = kGoldenQuadResponse;
  header_bad[19] ^= 0x04;
  Reply reply;
  ASSERT_EQ(decodeReply(header_bad.data(), header_bad.size(), reply), CodecError::kOk);
  EXPECT_FALSE(reply.header_crc_ok);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kIgnore), CodecError::kOk);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kCheckNonZero), CodecError::kBadHeaderCrc);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kRequire), CodecError::kBadHeaderCrc);

  Bytes data_bad = kGoldenBlockResponse;
  data_bad[22] ^= 0x10;  // a data byte
  ASSERT_EQ(decodeReply(data_bad.data(), data_bad.size(), reply), CodecError::kOk);
  EXPECT_TRUE(reply.header_crc_ok);
  EXPECT_FALSE(reply.data_crc_ok);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kIgnore), CodecError::kOk);
  EXPECT_EQ(checkReplyCrc(reply, CrcPolicy::kCheckNonZero), CodecError::kBadDataCrc);
}

TEST(ReplyMatch, ChecksWhatTheStockHostChecks) {
  Reply reply;
  ASSERT_EQ(decodeReply(kGoldenBlockResponse.data(), kGoldenBlockResponse.size(), reply),
            CodecError::kOk);
  EXPECT_EQ(matchReply(reply, {7, 1, true, 8}), CodecError::kOk);
  EXPECT_EQ(matchReply(reply, {7, kBroadcastNode, true, 8}), CodecError::kOk);
  EXPECT_EQ(matchReply(reply, {8, 1, true, 8}), CodecError::kLabelMismatch);
  EXPECT_EQ(matchReply(reply, {0, 1, true, 8}), CodecError::kLabelMismatch);  // 0 is a label too
  EXPECT_EQ(matchReply(reply, {7, 2, true, 8}), CodecError::kNodeMismatch);
  EXPECT_EQ(matchReply(reply, {7, 1, false, 0}), CodecError::kTcodeMismatch);
  EXPECT_EQ(matchReply(reply, {7, 1, true, 12}), CodecError::kLengthMismatch);
}

TEST(ReplyDecode, RandomBytesNeverGiveAnInconsistentReply) {
  std::mt19937 rng(3);
  Bytes b;
  for (int trial = 0; trial < 20000; ++trial) {
    b.resize(rng() % 80);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    if (b.size() >= 4 && (rng() & 1)) b[3] = static_cast<std::uint8_t>((rng() & 1) ? 0x60 : 0x70);
    Reply reply;
    const CodecError e = decodeReply(b.data(), b.size(), reply);
    Request req;
    decodeRequest(b.data(), b.size(), req);  // must not crash either
    if (e != CodecError::kOk) continue;
    if (reply.kind == ReplyKind::kExtraOnly) {
      EXPECT_EQ(b.size(), 8u);
    } else if (reply.kind == ReplyKind::kQuadlet) {
      EXPECT_EQ(b.size(), 28u);
    } else {
      EXPECT_EQ(b.size(), reply.length + 32u);
      EXPECT_EQ(reply.length % 4, 0);
    }
  }
}

TEST(ErrorNames, EveryValueHasADistinctName) {
  std::vector<std::string> names;
  for (int i = 0; i <= static_cast<int>(CodecError::kBadArgument); ++i) {
    names.emplace_back(errorName(static_cast<CodecError>(i)));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_NE(names[i], "unknown error");
    for (std::size_t j = i + 1; j < names.size(); ++j) EXPECT_NE(names[i], names[j]);
  }
  EXPECT_STREQ(tcodeName(Tcode::kBlockResponse), "BRESPONSE");
}

TEST(Broadcast, DerivedAsTheDvrkHostDoes) {
  EXPECT_EQ(dvrkBroadcastAddress(0x7F000001u), 0x7FFFFFFFu);  // 127.0.0.1 -> 127.255.255.255
  EXPECT_EQ(dvrkBroadcastAddress(0xA9FE0064u), 0xA9FEFFFFu);  // 169.254.0.100 -> 169.254.255.255
  EXPECT_EQ(dvrkBroadcastAddress(0xC0A80105u), 0xC0A801FFu);  // 192.168.1.5 -> 192.168.1.255
  EXPECT_EQ(dvrkBroadcastAddress(0xE6010203u), 0xFFFFFFFFu);  // 230.1.2.3 -> all ones
}

}  // namespace
}  // namespace petmoco::proto
