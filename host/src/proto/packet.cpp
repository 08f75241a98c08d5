// SPDX-License-Identifier: MIT
// Encoders and decoders of the dVRK 1394-over-UDP datagrams (see packet.hpp, docs/protocol.md).
#include "petmoco/proto/packet.hpp"

#include <cstring>

#include "petmoco/proto/crc.hpp"

namespace petmoco::proto {

namespace {

constexpr std::size_t kHeaderQuads = 3;  // q0..q2 of every 1394 packet here

bool validBlockLength(std::size_t nbytes) noexcept {
  return nbytes >= 4 && nbytes <= kMaxBlockBytes && nbytes % 4 == 0;
}

bool validHeader(const RequestHeader& h) noexcept {
  return h.node <= kBroadcastNode && h.tl <= kMaxTl && h.address <= 0xFFFFFFFFFFFFull;
}

// Writes FwCtrl and q0..q2 of a request; returns a pointer to the 1394 packet.
std::uint8_t* writeRequestHeader(std::uint8_t* out, const RequestHeader& h, Tcode tcode) noexcept {
  out[0] = h.fw_flags;
  out[1] = h.bus_generation;
  std::uint8_t* p = out + kFwCtrlSize;
  const std::uint32_t q0 = (static_cast<std::uint32_t>(kLocalBus) << 22) |
                           (static_cast<std::uint32_t>(h.node & 0x3F) << 16) |
                           (static_cast<std::uint32_t>(h.tl & 0x3F) << 10) |
                           (static_cast<std::uint32_t>(tcode) << 4);
  storeBe32(p, q0);
  storeBe32(p + 4, (static_cast<std::uint32_t>(kHostSourceId) << 16) |
                       static_cast<std::uint32_t>((h.address >> 32) & 0xFFFF));
  storeBe32(p + 8, static_cast<std::uint32_t>(h.address & 0xFFFFFFFFu));
  return p;
}

void writeReplyHeader(std::uint8_t* p, const ReplyHeader& h, Tcode tcode) noexcept {
  storeBe32(p, (static_cast<std::uint32_t>(h.dest_id) << 16) |
                   (static_cast<std::uint32_t>(h.tl & 0x3F) << 10) |
                   (static_cast<std::uint32_t>(tcode) << 4));
  storeBe32(p + 4, (static_cast<std::uint32_t>(h.source_bus & 0x3FF) << 22) |
                       (static_cast<std::uint32_t>(h.source_node & 0x3F) << 16) |
                       (static_cast<std::uint32_t>(h.rcode & 0xF) << 12));
  storeBe32(p + 8, 0);
}

}  // namespace

const char* tcodeName(Tcode tcode) noexcept {
  switch (tcode) {
    case Tcode::kQuadWrite:
      return "QWRITE";
    case Tcode::kBlockWrite:
      return "BWRITE";
    case Tcode::kQuadRead:
      return "QREAD";
    case Tcode::kBlockRead:
      return "BREAD";
    case Tcode::kQuadResponse:
      return "QRESPONSE";
    case Tcode::kBlockResponse:
      return "BRESPONSE";
  }
  return "UNKNOWN";
}

const char* errorName(CodecError error) noexcept {
  switch (error) {
    case CodecError::kOk:
      return "ok";
    case CodecError::kTooShort:
      return "too short";
    case CodecError::kBadLength:
      return "bad datagram length";
    case CodecError::kBadTcode:
      return "bad tcode";
    case CodecError::kBadDestBus:
      return "bad destination bus";
    case CodecError::kBadBlockLength:
      return "bad block length field";
    case CodecError::kBadHeaderCrc:
      return "bad header CRC";
    case CodecError::kBadDataCrc:
      return "bad data CRC";
    case CodecError::kLabelMismatch:
      return "transaction label mismatch";
    case CodecError::kNodeMismatch:
      return "source node mismatch";
    case CodecError::kTcodeMismatch:
      return "reply tcode does not answer the request";
    case CodecError::kLengthMismatch:
      return "block length mismatch";
    case CodecError::kExtraDataOnly:
      return "extra data only (board dropped the request)";
    case CodecError::kBufferTooSmall:
      return "buffer too small";
    case CodecError::kBadArgument:
      return "bad argument";
  }
  return "unknown error";
}

// ---- requests -------------------------------------------------------------------------------

EncodeResult encodeQuadRead(std::uint8_t* out, std::size_t capacity,
                            const RequestHeader& h) noexcept {
  if (!validHeader(h)) return {CodecError::kBadArgument, 0};
  if (capacity < kQuadReadSize) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* p = writeRequestHeader(out, h, Tcode::kQuadRead);
  storeBe32(p + 12, crc1394(p, 12));
  return {CodecError::kOk, kQuadReadSize};
}

EncodeResult encodeQuadWrite(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                             std::uint32_t value) noexcept {
  if (!validHeader(h)) return {CodecError::kBadArgument, 0};
  if (capacity < kQuadWriteSize) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* p = writeRequestHeader(out, h, Tcode::kQuadWrite);
  storeBe32(p + 12, value);
  storeBe32(p + 16, crc1394(p, 16));
  return {CodecError::kOk, kQuadWriteSize};
}

EncodeResult encodeBlockRead(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                             std::size_t nbytes) noexcept {
  if (!validHeader(h) || !validBlockLength(nbytes)) return {CodecError::kBadArgument, 0};
  if (capacity < kBlockReadSize) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* p = writeRequestHeader(out, h, Tcode::kBlockRead);
  storeBe32(p + 12, static_cast<std::uint32_t>(nbytes) << 16);
  storeBe32(p + 16, crc1394(p, 16));
  return {CodecError::kOk, kBlockReadSize};
}

namespace {
// Header of a block write, leaving the data area to the caller.
std::uint8_t* beginBlockWrite(std::uint8_t* out, const RequestHeader& h,
                              std::size_t nbytes) noexcept {
  std::uint8_t* p = writeRequestHeader(out, h, Tcode::kBlockWrite);
  storeBe32(p + 12, static_cast<std::uint32_t>(nbytes) << 16);
  storeBe32(p + 16, crc1394(p, 16));
  return p + 20;
}
}  // namespace

EncodeResult encodeBlockWrite(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                              const std::uint8_t* data, std::size_t nbytes) noexcept {
  if (!validHeader(h) || !validBlockLength(nbytes) || data == nullptr) {
    return {CodecError::kBadArgument, 0};
  }
  const std::size_t size = kBlockWriteOverhead + nbytes;
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* d = beginBlockWrite(out, h, nbytes);
  std::memmove(d, data, nbytes);
  storeBe32(d + nbytes, crc1394(d, nbytes));
  return {CodecError::kOk, size};
}

EncodeResult encodeBlockWriteQuadlets(std::uint8_t* out, std::size_t capacity,
                                      const RequestHeader& h, const std::uint32_t* quadlets,
                                      std::size_t nquads) noexcept {
  if (nquads > kMaxBlockBytes / 4) return {CodecError::kBadArgument, 0};
  const std::size_t nbytes = 4 * nquads;
  if (!validHeader(h) || !validBlockLength(nbytes) || quadlets == nullptr) {
    return {CodecError::kBadArgument, 0};
  }
  const std::size_t size = kBlockWriteOverhead + nbytes;
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* d = beginBlockWrite(out, h, nbytes);
  for (std::size_t i = 0; i < nquads; ++i) storeBe32(d + 4 * i, quadlets[i]);
  storeBe32(d + nbytes, crc1394(d, nbytes));
  return {CodecError::kOk, size};
}

bool readRequestFields(const std::uint8_t* in, std::size_t size, RequestFields& out) noexcept {
  out = RequestFields{};
  if (in == nullptr || size < kRequestFieldsSize) return false;
  out.fw_flags = in[0];
  out.bus_generation = in[1];
  const std::uint8_t* p = in + kFwCtrlSize;
  const std::uint32_t q0 = loadBe32(p);
  const std::uint32_t q1 = loadBe32(p + 4);
  const std::uint32_t q2 = loadBe32(p + 8);
  out.dest_bus = static_cast<std::uint16_t>(q0 >> 22);
  out.node = static_cast<std::uint8_t>((q0 >> 16) & 0x3F);
  out.tl = static_cast<std::uint8_t>((q0 >> 10) & 0x3F);
  out.rt = static_cast<std::uint8_t>((q0 >> 8) & 0x3);
  out.tcode = static_cast<std::uint8_t>((q0 >> 4) & 0xF);
  out.pri = static_cast<std::uint8_t>(q0 & 0xF);
  out.source_id = static_cast<std::uint16_t>(q1 >> 16);
  out.address = (static_cast<std::uint64_t>(q1 & 0xFFFF) << 32) | q2;
  out.q3 = loadBe32(p + 12);
  return true;
}

CodecError decodeRequest(const std::uint8_t* in, std::size_t size, Request& out) noexcept {
  out = Request{};
  RequestFields f;
  if (!readRequestFields(in, size, f)) return CodecError::kTooShort;
  out.header.fw_flags = f.fw_flags;
  out.header.bus_generation = f.bus_generation;
  const std::uint8_t* p = in + kFwCtrlSize;
  out.dest_bus = f.dest_bus;
  out.header.node = f.node;
  out.header.tl = f.tl;
  out.rt = f.rt;
  out.pri = f.pri;
  out.source_id = f.source_id;
  out.header.address = f.address;
  const unsigned tcode = f.tcode;
  switch (tcode) {
    case 0:
      out.tcode = Tcode::kQuadWrite;
      break;
    case 1:
      out.tcode = Tcode::kBlockWrite;
      break;
    case 4:
      out.tcode = Tcode::kQuadRead;
      break;
    case 5:
      out.tcode = Tcode::kBlockRead;
      break;
    default:
      return CodecError::kBadTcode;
  }
  switch (out.tcode) {
    case Tcode::kQuadRead:
      if (size != kQuadReadSize) return CodecError::kBadLength;
      out.header_crc = loadBe32(p + 12);
      out.header_crc_ok = out.header_crc == crc1394(p, 12);
      break;
    case Tcode::kQuadWrite:
      if (size != kQuadWriteSize)
        return size < kQuadWriteSize ? CodecError::kTooShort : CodecError::kBadLength;
      out.quadlet = f.q3;
      out.header_crc = loadBe32(p + 16);
      out.header_crc_ok = out.header_crc == crc1394(p, 16);
      break;
    case Tcode::kBlockRead:
    case Tcode::kBlockWrite: {
      const std::size_t header_size = kBlockReadSize;
      if (size < header_size) return CodecError::kTooShort;
      out.length = f.length();
      out.ext_tcode = static_cast<std::uint16_t>(f.q3 & 0xFFFF);
      out.header_crc = loadBe32(p + 16);
      out.header_crc_ok = out.header_crc == crc1394(p, 16);
      if (!validBlockLength(out.length)) return CodecError::kBadBlockLength;
      if (out.tcode == Tcode::kBlockRead) {
        if (size != kBlockReadSize) return CodecError::kBadLength;
      } else {
        const std::size_t expected = kBlockWriteOverhead + out.length;
        if (size < expected) return CodecError::kTooShort;
        if (size != expected) return CodecError::kBadLength;
        out.data = p + 20;
        out.data_crc = loadBe32(out.data + out.length);
        out.data_crc_ok = out.data_crc == crc1394(out.data, out.length);
      }
      break;
    }
    default:
      return CodecError::kBadTcode;
  }
  if (out.dest_bus != kLocalBus) return CodecError::kBadDestBus;
  return CodecError::kOk;
}

// ---- extra data ----------------------------------------------------------------------------

void encodeExtraData(const ExtraData& extra, std::uint8_t* out) noexcept {
  out[0] = extra.flags;
  out[1] = extra.bus_generation;
  out[2] = extra.num_state_invalid;
  out[3] = extra.num_packet_error;
  storeBe16(out + 4, extra.receive_ticks);
  storeBe16(out + 6, extra.total_ticks);
}

ExtraData decodeExtraData(const std::uint8_t* in) noexcept {
  ExtraData extra;
  extra.flags = in[0];
  extra.bus_generation = in[1];
  extra.num_state_invalid = in[2];
  extra.num_packet_error = in[3];
  extra.receive_ticks = loadBe16(in + 4);
  extra.total_ticks = loadBe16(in + 6);
  return extra;
}

// ---- replies -------------------------------------------------------------------------------

ReplyHeader replyHeaderFor(const Request& request, std::uint8_t board_node) noexcept {
  ReplyHeader h;
  h.dest_id = request.source_id;
  h.tl = request.header.tl;
  h.source_node = board_node;
  h.source_bus = kLocalBus;
  h.rcode = 0;
  return h;
}

EncodeResult encodeQuadResponse(std::uint8_t* out, std::size_t capacity, const ReplyHeader& h,
                                std::uint32_t value, const ExtraData& extra, CrcFill crc) noexcept {
  if (h.tl > kMaxTl || h.source_node > kBroadcastNode) return {CodecError::kBadArgument, 0};
  if (capacity < kQuadResponseSize) return {CodecError::kBufferTooSmall, 0};
  writeReplyHeader(out, h, Tcode::kQuadResponse);
  storeBe32(out + 12, value);
  storeBe32(out + 16, crc == CrcFill::kCompute ? crc1394(out, 16) : 0u);
  encodeExtraData(extra, out + 20);
  return {CodecError::kOk, kQuadResponseSize};
}

namespace {
std::uint8_t* beginBlockResponse(std::uint8_t* out, const ReplyHeader& h, std::size_t nbytes,
                                 CrcFill crc) noexcept {
  writeReplyHeader(out, h, Tcode::kBlockResponse);
  storeBe32(out + 12, static_cast<std::uint32_t>(nbytes) << 16);
  storeBe32(out + 16, crc == CrcFill::kCompute ? crc1394(out, 16) : 0u);
  return out + 20;
}
}  // namespace

EncodeResult encodeBlockResponse(std::uint8_t* out, std::size_t capacity, const ReplyHeader& h,
                                 const std::uint8_t* data, std::size_t nbytes,
                                 const ExtraData& extra, CrcFill crc) noexcept {
  if (h.tl > kMaxTl || h.source_node > kBroadcastNode || !validBlockLength(nbytes) ||
      data == nullptr) {
    return {CodecError::kBadArgument, 0};
  }
  const std::size_t size = kBlockResponseOverhead + nbytes;
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* d = beginBlockResponse(out, h, nbytes, crc);
  std::memmove(d, data, nbytes);
  storeBe32(d + nbytes, crc == CrcFill::kCompute ? crc1394(d, nbytes) : 0u);
  encodeExtraData(extra, d + nbytes + kCrcSize);
  return {CodecError::kOk, size};
}

EncodeResult encodeBlockResponseQuadlets(std::uint8_t* out, std::size_t capacity,
                                         const ReplyHeader& h, const std::uint32_t* quadlets,
                                         std::size_t nquads, const ExtraData& extra,
                                         CrcFill crc) noexcept {
  if (nquads > kMaxBlockBytes / 4) return {CodecError::kBadArgument, 0};
  const std::size_t nbytes = 4 * nquads;
  if (h.tl > kMaxTl || h.source_node > kBroadcastNode || !validBlockLength(nbytes) ||
      quadlets == nullptr) {
    return {CodecError::kBadArgument, 0};
  }
  const std::size_t size = kBlockResponseOverhead + nbytes;
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  std::uint8_t* d = beginBlockResponse(out, h, nbytes, crc);
  for (std::size_t i = 0; i < nquads; ++i) storeBe32(d + 4 * i, quadlets[i]);
  storeBe32(d + nbytes, crc == CrcFill::kCompute ? crc1394(d, nbytes) : 0u);
  encodeExtraData(extra, d + nbytes + kCrcSize);
  return {CodecError::kOk, size};
}

EncodeResult encodeExtraOnlyResponse(std::uint8_t* out, std::size_t capacity,
                                     const ExtraData& extra) noexcept {
  if (capacity < kExtraDataSize) return {CodecError::kBufferTooSmall, 0};
  encodeExtraData(extra, out);
  return {CodecError::kOk, kExtraDataSize};
}

CodecError decodeReply(const std::uint8_t* in, std::size_t size, Reply& out) noexcept {
  out = Reply{};
  if (in == nullptr || size < kExtraDataSize) return CodecError::kTooShort;
  if (size == kExtraDataSize) {
    out.kind = ReplyKind::kExtraOnly;
    out.extra = decodeExtraData(in);
    return CodecError::kOk;
  }
  if (size < kQuadResponseSize) return CodecError::kTooShort;
  const std::uint32_t q0 = loadBe32(in);
  const std::uint32_t q1 = loadBe32(in + 4);
  out.header.dest_id = static_cast<std::uint16_t>(q0 >> 16);
  out.header.tl = static_cast<std::uint8_t>((q0 >> 10) & 0x3F);
  out.header.source_bus = static_cast<std::uint16_t>(q1 >> 22);
  out.header.source_node = static_cast<std::uint8_t>((q1 >> 16) & 0x3F);
  out.header.rcode = static_cast<std::uint8_t>((q1 >> 12) & 0xF);
  const unsigned tcode = (q0 >> 4) & 0xF;
  if (tcode == 6) {
    out.tcode = Tcode::kQuadResponse;
    out.kind = ReplyKind::kQuadlet;
    if (size != kQuadResponseSize) return CodecError::kBadLength;
    out.quadlet = loadBe32(in + 12);
    out.header_crc = loadBe32(in + 16);
    out.header_crc_ok = out.header_crc == crc1394(in, 16);
    out.extra = decodeExtraData(in + 20);
    return CodecError::kOk;
  }
  if (tcode != 7) return CodecError::kBadTcode;
  out.tcode = Tcode::kBlockResponse;
  out.kind = ReplyKind::kBlock;
  const std::uint32_t q3 = loadBe32(in + 12);
  out.length = static_cast<std::uint16_t>(q3 >> 16);
  out.header_crc = loadBe32(in + 16);
  out.header_crc_ok = out.header_crc == crc1394(in, 16);
  if (!validBlockLength(out.length)) return CodecError::kBadBlockLength;
  const std::size_t expected = kBlockResponseOverhead + out.length;
  if (size < expected) return CodecError::kTooShort;
  if (size != expected) return CodecError::kBadLength;
  out.data = in + 20;
  out.data_crc = loadBe32(out.data + out.length);
  out.data_crc_ok = out.data_crc == crc1394(out.data, out.length);
  out.extra = decodeExtraData(out.data + out.length + kCrcSize);
  return CodecError::kOk;
}

CodecError checkReplyCrc(const Reply& reply, CrcPolicy policy) noexcept {
  if (policy == CrcPolicy::kIgnore || reply.kind == ReplyKind::kExtraOnly) return CodecError::kOk;
  const bool non_zero_only = policy == CrcPolicy::kCheckNonZero;
  if (!reply.header_crc_ok && !(non_zero_only && reply.header_crc == 0)) {
    return CodecError::kBadHeaderCrc;
  }
  if (reply.kind == ReplyKind::kBlock && !reply.data_crc_ok &&
      !(non_zero_only && reply.data_crc == 0)) {
    return CodecError::kBadDataCrc;
  }
  return CodecError::kOk;
}

CodecError matchReply(const Reply& reply, const ReplyExpectation& expected) noexcept {
  if (reply.kind == ReplyKind::kExtraOnly) return CodecError::kExtraDataOnly;
  const bool is_block = reply.kind == ReplyKind::kBlock;
  if (is_block != expected.block) return CodecError::kTcodeMismatch;
  if (reply.header.tl != expected.tl) return CodecError::kLabelMismatch;
  if (expected.node != kBroadcastNode && reply.header.source_node != expected.node) {
    return CodecError::kNodeMismatch;
  }
  if (is_block && reply.length != expected.length) return CodecError::kLengthMismatch;
  return CodecError::kOk;
}

}  // namespace petmoco::proto
