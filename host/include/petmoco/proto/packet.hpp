// SPDX-License-Identifier: MIT
// Codec of the dVRK 1394-over-UDP protocol (FwCtrl, 1394 header, quadlet/block read/write, extra
// data).
//
// Every function works on caller-provided bytes: encoders write into a buffer and return the size,
// decoders fill a plain struct and return a CodecError. Nothing allocates or throws. All multi-byte
// fields are big-endian on the wire. The host side (requests out, replies in) and the board side
// (requests in, replies out) use the same functions. Wire tables: docs/protocol.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "petmoco/proto/bytes.hpp"

namespace petmoco::proto {

inline constexpr std::uint16_t kUdpPort = 1394;  ///< the board's UDP port (fixed)

/// The board's Ethernet MAC address FA:61:0E:13:94:0N, N the board id (0..15) of its switch.
constexpr std::array<std::uint8_t, 6> boardMac(int board_id) noexcept {
  return {0xFA, 0x61, 0x0E, 0x13, 0x94, static_cast<std::uint8_t>(board_id & 0xF)};
}

/// IEEE-1394 transaction codes used by the protocol.
enum class Tcode : std::uint8_t {
  kQuadWrite = 0,
  kBlockWrite = 1,
  kQuadRead = 4,
  kBlockRead = 5,
  kQuadResponse = 6,
  kBlockResponse = 7,
};
const char* tcodeName(Tcode tcode) noexcept;

// Node ids and bus ids (1394 node id = bus[15:6] | node[5:0]).
inline constexpr std::uint8_t kBroadcastNode = 0x3F;  ///< FireWire broadcast node
inline constexpr std::uint8_t kHostNode = 0x10;       ///< the "PC" source node the dVRK host uses
inline constexpr std::uint16_t kLocalBus = 0x3FF;     ///< the only destination bus a board accepts
inline constexpr std::uint16_t kHostSourceId = 0xFFD0;  ///< q1[31:16] of every host request
inline constexpr std::uint8_t kMaxTl = 0x3F;            ///< transaction labels are 6 bits

// FwCtrl byte 0 flags (request prefix).
inline constexpr std::uint8_t kFwCtrlNoForward = 0x01;

// Sizes in bytes.
inline constexpr std::size_t kFwCtrlSize = 2;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kExtraDataSize = 8;
inline constexpr std::size_t kQuadReadSize = kFwCtrlSize + 16;              ///< 18 B
inline constexpr std::size_t kQuadWriteSize = kFwCtrlSize + 20;             ///< 22 B
inline constexpr std::size_t kBlockReadSize = kFwCtrlSize + 20;             ///< 22 B
inline constexpr std::size_t kBlockWriteOverhead = kFwCtrlSize + 24;        ///< 26 B + data
inline constexpr std::size_t kQuadResponseSize = 20 + kExtraDataSize;       ///< 28 B
inline constexpr std::size_t kBlockResponseOverhead = 24 + kExtraDataSize;  ///< 32 B + data
/// Largest block payload: the board's 2048-byte packet memory minus the 24 bytes of header and CRCs
/// (the stock host's limit on an interface with a large MTU; 1440 B at MTU 1500).
inline constexpr std::size_t kMaxBlockBytes = 2024;
inline constexpr std::size_t kMaxDatagramSize = kBlockResponseOverhead + kMaxBlockBytes;  ///< 2056

/// What went wrong, as a value (decoders never throw).
enum class CodecError : std::uint8_t {
  kOk = 0,
  kTooShort,        ///< fewer bytes than the smallest valid datagram of this kind
  kBadLength,       ///< datagram size does not match what its tcode and length field require
  kBadTcode,        ///< tcode is not one this direction of the protocol uses
  kBadDestBus,      ///< request destination bus is not 0x3FF (a board drops it)
  kBadBlockLength,  ///< block length field is 0, not a multiple of 4, or over kMaxBlockBytes
  kBadHeaderCrc,    ///< header CRC is not the IEEE-1394 CRC of the header (only when checked)
  kBadDataCrc,      ///< data CRC is not the IEEE-1394 CRC of the data (only when checked)
  kLabelMismatch,   ///< reply transaction label is not the request's
  kNodeMismatch,    ///< reply source node is not the requested node (non-broadcast request)
  kTcodeMismatch,   ///< reply kind (quadlet/block) does not answer the request
  kLengthMismatch,  ///< block reply length differs from the requested length
  kExtraDataOnly,   ///< an 8-byte extra-data-only reply: the board dropped the request
  kBufferTooSmall,  ///< encoder: the output buffer cannot hold the datagram
  kBadArgument,     ///< encoder: a field is out of range (node > 63, tl > 63, bad block size)
};
const char* errorName(CodecError error) noexcept;

/// Fields common to every request (the 2-byte FwCtrl prefix and the 1394 header).
struct RequestHeader {
  std::uint8_t fw_flags = 0;        ///< FwCtrl byte 0 (kFwCtrlNoForward)
  std::uint8_t bus_generation = 0;  ///< FwCtrl byte 1: the host's FireWire bus generation
  std::uint8_t node = 0;            ///< destination node 0..63 (0x3F broadcast)
  std::uint8_t tl = 0;              ///< transaction label 0..63
  std::uint64_t address = 0;        ///< 48-bit destination offset (a board decodes [15:0])
};

/// Result of an encoder: the datagram size, or an error and size 0.
struct EncodeResult {
  CodecError error = CodecError::kOk;
  std::size_t size = 0;
  explicit operator bool() const noexcept { return error == CodecError::kOk; }
};

// Host side: requests. Each writes the whole datagram (FwCtrl + packet) with the header CRC (and
// the data CRC of a block write) computed as the dVRK host does.
EncodeResult encodeQuadRead(std::uint8_t* out, std::size_t capacity,
                            const RequestHeader& h) noexcept;
EncodeResult encodeQuadWrite(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                             std::uint32_t value) noexcept;
/// `nbytes` must be a multiple of 4 in 4..kMaxBlockBytes.
EncodeResult encodeBlockRead(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                             std::size_t nbytes) noexcept;
/// `data` holds `nbytes` bytes already in wire order (big-endian quadlets).
EncodeResult encodeBlockWrite(std::uint8_t* out, std::size_t capacity, const RequestHeader& h,
                              const std::uint8_t* data, std::size_t nbytes) noexcept;
/// Same, from `nquads` host-order quadlets (each stored big-endian).
EncodeResult encodeBlockWriteQuadlets(std::uint8_t* out, std::size_t capacity,
                                      const RequestHeader& h, const std::uint32_t* quadlets,
                                      std::size_t nquads) noexcept;

/// The fields of a request's FwCtrl prefix and first four quadlets as they stand on the wire: no
/// check of the tcode, the size, the bus or the CRCs. For a receiver that applies its own rules to
/// them (the board's reference model); decodeRequest reads the same fields through it.
struct RequestFields {
  std::uint8_t fw_flags = 0;        ///< FwCtrl byte 0
  std::uint8_t bus_generation = 0;  ///< FwCtrl byte 1
  std::uint16_t dest_bus = 0;       ///< q0[31:22]
  std::uint8_t node = 0;            ///< q0[21:16]
  std::uint8_t tl = 0;              ///< q0[15:10]
  std::uint8_t rt = 0;              ///< q0[9:8]
  std::uint8_t tcode = 0;           ///< q0[7:4], any value
  std::uint8_t pri = 0;             ///< q0[3:0]
  std::uint16_t source_id = 0;      ///< q1[31:16]
  std::uint64_t address = 0;        ///< {q1[15:0], q2}
  std::uint32_t q3 = 0;  ///< QWRITE data; {length, extended tcode} of a block request; QREAD CRC
  std::uint16_t length() const noexcept { return static_cast<std::uint16_t>(q3 >> 16); }
};
inline constexpr std::size_t kRequestFieldsSize = kFwCtrlSize + 16;  ///< 18 B: FwCtrl + q0..q3
/// Reads the fields of a datagram of at least kRequestFieldsSize bytes; false (and `out` reset)
/// when it is shorter.
bool readRequestFields(const std::uint8_t* in, std::size_t size, RequestFields& out) noexcept;

/// A decoded request (board side). `data` points into the decoded datagram.
struct Request {
  RequestHeader header;
  Tcode tcode = Tcode::kQuadRead;
  std::uint16_t dest_bus = kLocalBus;
  std::uint16_t source_id = 0;         ///< q1[31:16], 0xFFD0 from the stock host
  std::uint8_t rt = 0;                 ///< q0[9:8]
  std::uint8_t pri = 0;                ///< q0[3:0]
  std::uint32_t quadlet = 0;           ///< QWRITE data
  std::uint16_t length = 0;            ///< BREAD/BWRITE data length in bytes
  std::uint16_t ext_tcode = 0;         ///< q3[15:0] of block requests
  const std::uint8_t* data = nullptr;  ///< BWRITE data (big-endian quadlets), `length` bytes
  std::uint32_t header_crc = 0;
  std::uint32_t data_crc = 0;  ///< BWRITE only
  bool header_crc_ok = false;
  bool data_crc_ok = false;  ///< BWRITE only
};

/// Decodes a request datagram. Checks the size for its tcode exactly, the tcode (0/1/4/5), the
/// destination bus (0x3FF) and the block length field. CRCs are computed and reported in
/// `header_crc_ok`/`data_crc_ok` but do not fail the decode (Rev 7 boards do not check them).
CodecError decodeRequest(const std::uint8_t* in, std::size_t size, Request& out) noexcept;

/// The 8 bytes the board appends to every reply.
struct ExtraData {
  std::uint8_t flags = 0;           ///< kExtra* bits
  std::uint8_t bus_generation = 0;  ///< the FPGA's FireWire bus generation
  std::uint8_t num_state_invalid = 0;
  std::uint8_t num_packet_error = 0;
  std::uint16_t receive_ticks = 0;  ///< time to receive the request, 49.152 MHz ticks
  std::uint16_t total_ticks = 0;    ///< time to receive and reply, 49.152 MHz ticks
};
inline constexpr std::uint8_t kExtraBusReset = 0x01;
inline constexpr std::uint8_t kExtraPacketDropped = 0x02;
inline constexpr std::uint8_t kExtraInternalError = 0x04;
inline constexpr std::uint8_t kExtraSummaryError = 0x08;
inline constexpr std::uint8_t kExtraNoForward = 0x10;       ///< Rev 9+
inline constexpr std::uint8_t kExtraSourcePortMask = 0x60;  ///< Rev 9+

void encodeExtraData(const ExtraData& extra, std::uint8_t* out) noexcept;  ///< writes 8 bytes
ExtraData decodeExtraData(const std::uint8_t* in) noexcept;                ///< reads 8 bytes

/// Fields of a reply's 1394 header as the board fills them.
struct ReplyHeader {
  std::uint16_t dest_id =
      kHostSourceId;                     ///< q0[31:16]: the requester's id, copied from the request
  std::uint8_t tl = 0;                   ///< echoed transaction label
  std::uint8_t source_node = 0;          ///< q1[21:16]: the answering board's node
  std::uint16_t source_bus = kLocalBus;  ///< q1[31:22]
  std::uint8_t rcode = 0;                ///< q1[15:12], 0 = complete
};

/// Whether reply encoders fill the CRC fields (a Rev 7 board sends 0 in both).
enum class CrcFill : std::uint8_t { kCompute, kZero };

// Board side: replies.
EncodeResult encodeQuadResponse(std::uint8_t* out, std::size_t capacity, const ReplyHeader& h,
                                std::uint32_t value, const ExtraData& extra,
                                CrcFill crc = CrcFill::kCompute) noexcept;
EncodeResult encodeBlockResponse(std::uint8_t* out, std::size_t capacity, const ReplyHeader& h,
                                 const std::uint8_t* data, std::size_t nbytes,
                                 const ExtraData& extra, CrcFill crc = CrcFill::kCompute) noexcept;
EncodeResult encodeBlockResponseQuadlets(std::uint8_t* out, std::size_t capacity,
                                         const ReplyHeader& h, const std::uint32_t* quadlets,
                                         std::size_t nquads, const ExtraData& extra,
                                         CrcFill crc = CrcFill::kCompute) noexcept;
EncodeResult encodeExtraOnlyResponse(std::uint8_t* out, std::size_t capacity,
                                     const ExtraData& extra) noexcept;
/// The reply header that answers `request` from node `board_node` (TL and requester id echoed).
ReplyHeader replyHeaderFor(const Request& request, std::uint8_t board_node) noexcept;

enum class ReplyKind : std::uint8_t { kQuadlet, kBlock, kExtraOnly };

/// A decoded reply (host side). `data` points into the decoded datagram.
struct Reply {
  ReplyKind kind = ReplyKind::kQuadlet;
  ReplyHeader header;
  Tcode tcode = Tcode::kQuadResponse;
  std::uint32_t quadlet = 0;           ///< QRESPONSE data
  std::uint16_t length = 0;            ///< BRESPONSE data length in bytes
  const std::uint8_t* data = nullptr;  ///< BRESPONSE data (big-endian quadlets)
  std::uint32_t header_crc = 0;
  std::uint32_t data_crc = 0;
  bool header_crc_ok = false;
  bool data_crc_ok = false;
  ExtraData extra;
};

/// Decodes a reply datagram: exactly 8 bytes is extra-data-only (returns kOk with kind kExtraOnly);
/// otherwise the tcode must be 6 (exactly 28 bytes) or 7 (exactly length + 32 bytes).
CodecError decodeReply(const std::uint8_t* in, std::size_t size, Reply& out) noexcept;

/// How a receiver treats reply CRCs.
enum class CrcPolicy : std::uint8_t {
  kIgnore,        ///< as the stock host and Rev 7 boards: never checked
  kCheckNonZero,  ///< a zero CRC field is accepted (Rev 7 sends 0); any other value must match
  kRequire,       ///< every CRC must match
};
/// kOk, kBadHeaderCrc or kBadDataCrc for a decoded reply under `policy`.
CodecError checkReplyCrc(const Reply& reply, CrcPolicy policy) noexcept;

/// What a host expects of the reply to one read.
struct ReplyExpectation {
  std::uint8_t tl = 0;
  std::uint8_t node = 0;     ///< requested node; 0x3F accepts any source node
  bool block = false;        ///< BREAD (true) or QREAD (false)
  std::uint16_t length = 0;  ///< block length in bytes
};
/// Checks a decoded non-extra-only reply against the request it should answer (the checks the
/// stock host makes): kTcodeMismatch, kLabelMismatch, kNodeMismatch, kLengthMismatch or kOk.
CodecError matchReply(const Reply& reply, const ReplyExpectation& expected) noexcept;

/// The dVRK host's broadcast address for an IPv4 address in host byte order ("classful" guess on
/// the first octet: <128 -> a.255.255.255, <192 -> a.b.255.255, <224 -> a.b.c.255, else all ones).
constexpr std::uint32_t dvrkBroadcastAddress(std::uint32_t ip) noexcept {
  const std::uint32_t first = ip >> 24;
  if (first < 128) return ip | 0x00FFFFFFu;
  if (first < 192) return ip | 0x0000FFFFu;
  if (first < 224) return ip | 0x000000FFu;
  return 0xFFFFFFFFu;
}

}  // namespace petmoco::proto
