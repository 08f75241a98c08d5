// SPDX-License-Identifier: MIT
// A minimal board responder for in-process tests: answers quadlet reads from a register table and
// block reads at 0 with a fixed 60-quadlet block, without allocating. It can be told to be silent.
#pragma once

#include <array>
#include <cstdint>

#include "petmoco/net/transport.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::test {

class FakeBoard final : public net::DatagramHandler {
 public:
  explicit FakeBoard(int board_id = 0) : board_id_(board_id) {
    regs_[proto::board_reg::kStatus] = 0x80000000u | static_cast<std::uint32_t>(board_id) << 24;
    regs_[proto::board_reg::kVersion] = proto::kHardwareVersionDqla;
    regs_[proto::board_reg::kFVersion] = 7;
    regs_[proto::board_reg::kEthRes] = 0xA0180000u;
    regs_[proto::board_reg::kIpAddr] = 0xFFFFFFFFu;
    block_[1] = regs_[proto::board_reg::kStatus];
    for (int k = 0; k < 8; ++k) block_[static_cast<std::size_t>(12 + k)] = proto::kEncMidRange;
  }

  void handle(const std::uint8_t* request, std::size_t size, net::Destination,
              net::ReplyBuffer& reply) noexcept override {
    reply.size = 0;
    ++requests_;
    proto::Request r;
    if (proto::decodeRequest(request, size, r) != proto::CodecError::kOk) return;
    if (r.header.node != board_id_ && r.header.node != proto::kBroadcastNode) return;
    const auto addr = static_cast<std::uint16_t>(r.header.address & 0xFFFF);
    if (r.tcode == proto::Tcode::kQuadWrite) {
      if (addr < 16) regs_[addr] = r.quadlet;
      return;
    }
    if (silent_) return;
    if (silent_unicast_ && r.header.node != proto::kBroadcastNode) return;
    const proto::ReplyHeader h = proto::replyHeaderFor(r, static_cast<std::uint8_t>(board_id_));
    proto::EncodeResult e;
    if (r.tcode == proto::Tcode::kQuadRead) {
      e = proto::encodeQuadResponse(reply.data, reply.capacity, h, addr < 16 ? regs_[addr] : 0, {},
                                    proto::CrcFill::kZero);
    } else if (r.tcode == proto::Tcode::kBlockRead && addr == 0 && r.length == 240) {
      block_[0] = timestamp_;
      e = proto::encodeBlockResponseQuadlets(reply.data, reply.capacity, h, block_.data(), 60, {},
                                             proto::CrcFill::kZero);
    }
    if (e) reply.size = e.size;
  }

  std::array<std::uint32_t, 16>& regs() { return regs_; }
  std::array<std::uint32_t, 60>& block() { return block_; }
  void setSilent(bool silent) { silent_ = silent; }
  /// Answer broadcast reads only (a board that is there but whose unicast replies are lost).
  void setSilentUnicast(bool silent) { silent_unicast_ = silent; }
  void setTimestamp(std::uint32_t t) { timestamp_ = t; }
  std::uint64_t requests() const { return requests_; }

 private:
  int board_id_;
  std::array<std::uint32_t, 16> regs_{};
  std::array<std::uint32_t, 60> block_{};
  bool silent_ = false;
  bool silent_unicast_ = false;
  std::uint32_t timestamp_ = 49151;
  std::uint64_t requests_ = 0;
};

}  // namespace petmoco::test
