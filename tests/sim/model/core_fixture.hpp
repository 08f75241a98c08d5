// SPDX-License-Identifier: MIT
// Test fixture for the board-core model: one board (id 3), an idle encoder bank, a cycle clock.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>

#include "petmoco/model/board_core.hpp"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/proto/packet.hpp"
#include "support/frames.hpp"

namespace petmoco::test {

class CoreTest : public ::testing::Test {
 protected:
  static constexpr int kId = 3;

  model::CoreContext ctxAt(std::uint64_t cycle) {
    model::CoreContext c;
    c.decision_cycle = cycle;
    c.rx_time = rx_time_;
    c.enc = &bank_;
    c.digin = digin_;
    return c;
  }
  /// Sends a frame decided at `cycle`; the result is kept in last_.
  const model::CoreResult& sendAt(const Bytes& f, std::uint64_t cycle, bool mac_error = false) {
    cycle_ = cycle;
    frame_ = f;
    last_ = core_.process(frame_.data(), frame_.size(), mac_error, ctxAt(cycle));
    return last_;
  }
  const model::CoreResult& send(const Bytes& f, bool mac_error = false) {
    return sendAt(f, cycle_ + 1000, mac_error);
  }
  /// A 1394 request by UDP to our MAC and IP.
  const model::CoreResult& sendUdp(const Bytes& req) {
    return send(udpFrame(req, boardMacOf(kId), kBoardIp));
  }
  /// Decodes the 1394 reply of the last UDP reply frame (fails the test if there is none).
  proto::Reply udpReply() {
    proto::Reply r;
    EXPECT_TRUE(last_.replied);
    EXPECT_GE(last_.reply.size(), 42u + 8u);
    if (last_.reply.size() < 50) return r;
    EXPECT_EQ(proto::decodeReply(last_.reply.data() + 42, last_.reply.size() - 42, r),
              proto::CodecError::kOk);
    return r;
  }
  std::uint32_t qread(unsigned addr, unsigned node = kId) {
    sendUdp(quadRead(reqHeader(node, addr)));
    const proto::Reply r = udpReply();
    EXPECT_EQ(r.kind, proto::ReplyKind::kQuadlet);
    return r.quadlet;
  }
  void qwrite(unsigned addr, std::uint32_t v, unsigned node = kId) {
    sendUdp(quadWrite(reqHeader(node, addr), v));
    EXPECT_FALSE(last_.replied);
    EXPECT_TRUE(last_.applied);
    EXPECT_EQ(last_.drop, model::Drop::kNone);
  }
  /// Gives the board our IP with an IPADDR write (as dVRK discovery does).
  void assignIp() { qwrite(11, ipReg(kBoardIp)); }

  model::BoardCore core_{kId};
  model::EncBank bank_;
  std::uint64_t cycle_ = 1000;
  std::uint16_t rx_time_ = 77;
  std::uint32_t digin_ = 0;
  Bytes frame_;
  model::CoreResult last_;
};

}  // namespace petmoco::test
