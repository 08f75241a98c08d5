// SPDX-License-Identifier: MIT
// The Board API over the in-process transport to the board-core model (petmoco::model::BoardCore
// with the cycle-accurate encoder bank, moving lines), and to a fake responder for the error
// paths and the allocation count. Deterministic, no sockets.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "petmoco/board/board.hpp"
#include "petmoco/cosim/core_transport.hpp"
#include "petmoco/cosim/model_board.hpp"
#include "petmoco/error.hpp"
#include "petmoco/net/fault_injection.hpp"
#include "petmoco/net/transport.hpp"
#include "petmoco/plant/lines.hpp"
#include "support/alloc_counter.hpp"
#include "support/fake_board.hpp"

namespace petmoco::board {
namespace {

constexpr double kFs = 49.152e6;
constexpr std::uint32_t kLoopback = 0x7F000001;  // 127.0.0.1, host order

/// Channel positions: stationary at p0 until `start`, then `cps` counts/s (per channel).
struct Ramp {
  std::array<double, 8> cps{};
  std::array<std::int64_t, 8> p0{};
  std::uint64_t start = 0;
  std::array<std::int64_t, 8> stop{};  ///< stop at this position if not 0 (moving up)
  std::int64_t at(int ch, std::uint64_t cycle) const {
    const auto k = static_cast<std::size_t>(ch - 1);
    if (cycle <= start) return p0[k];
    const double dt = static_cast<double>(cycle - start) / kFs;
    std::int64_t p = p0[k] + static_cast<std::int64_t>(std::floor(cps[k] * dt));
    if (stop[k] != 0 && p > stop[k]) p = stop[k];
    return p;
  }
};

/// A Board on the model core through InProcessTransport.
struct ModelRig {
  explicit ModelRig(const Ramp& ramp = {}, int board_id = 0, BoardOptions options = {})
      : lines([ramp](int ch, std::uint64_t c) { return ramp.at(ch, c); }, 3000),
        core(board_id, lines),
        handler(core, link(board_id)),
        transport(handler) {
    if (options.board_id < 0) options.board_id = -1;
    board = std::make_unique<Board>(transport, kLoopback, options);
  }
  static cosim::LinkConfig link(int board_id) {
    cosim::LinkConfig l;
    l.board_id = board_id;
    return l;
  }
  plant::FunctionLines lines;
  cosim::ModelBoard core;
  cosim::CoreDatagramHandler handler;
  net::InProcessTransport transport;
  std::unique_ptr<Board> board;
};

TEST(BoardOverModel, DiscoversTheBoardAsTheStockHostAndAssignsItsIp) {
  ModelRig rig({}, 3);
  const BoardInfo& info = rig.board->info();
  EXPECT_EQ(info.board_id, 3);  // from the broadcast STATUS read (board_id = -1)
  EXPECT_EQ(info.hardware, 0x44514C41u);
  EXPECT_EQ(info.hardware_name, "DQLA");
  EXPECT_EQ(info.firmware, 7u);
  EXPECT_EQ(info.fpga_version, 2);
  EXPECT_EQ(info.num_channels, 8);
  EXPECT_EQ(info.debug, 0u);
  // 127.0.0.1 with its first octet in [7:0] (the stock host writes sin_addr.s_addr).
  EXPECT_EQ(info.ip_register, 0x0100007Fu);
  EXPECT_EQ(rig.core.core().ipAddress(), 0x0100007Fu);
  // The stock host's first seven discovery datagrams (BasePort::ScanNodes) for one node: 2
  // broadcast writes, 4 broadcast reads, 6 unicast reads; the PHY request is kept in PHYCTRL.
  EXPECT_EQ(rig.handler.counters().requests, 12u);
  EXPECT_EQ(rig.handler.counters().replies, 10u);
  EXPECT_EQ(rig.board->readQuadlet(BoardReg::kPhyCtrl), 0u);
}

TEST(BoardOverModel, DiscoveryOfAnAbsentBoardIdTimesOutNamingIt) {
  plant::StillLines still(3000);
  cosim::ModelBoard core(1, still);
  cosim::CoreDatagramHandler handler(core, ModelRig::link(1));
  net::InProcessTransport transport(handler);
  BoardOptions options;
  options.board_id = 5;  // the broadcasts are answered by board 1; node 5 stays silent
  try {
    Board board(transport, kLoopback, options);
    FAIL() << "no exception";
  } catch (const TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("no reply from node 5"), std::string::npos) << e.what();
    // The broadcast came from board 1, so the rotary switch is the likely cause.
    EXPECT_NE(std::string(e.what()).find("rotary-switch"), std::string::npos) << e.what();
  }
}

// A board whose replies take 40 ms (a loaded host) is found with the default options; the stock
// 20 ms timeout failed about one start in three under load.
TEST(BoardOverFake, SlowBoardIsDiscoveredWithTheDefaultTimeout) {
  test::FakeBoard fake;
  net::InProcessTransport inner(fake);
  net::FaultConfig faults;
  faults.delay_reply = 1.0;
  faults.delay = std::chrono::microseconds(40000);
  net::FaultInjectingTransport slow(inner, faults);
  Board board(slow, kLoopback);
  EXPECT_EQ(board.info().hardware_name, "DQLA");
}

// Lost replies are retried: with 30 % of the replies dropped every discovery read still succeeds
// within its attempts (the seed is fixed; one attempt each failed for this seed).
TEST(BoardOverFake, DiscoveryRetriesLostReplies) {
  test::FakeBoard fake;
  net::InProcessTransport inner(fake);
  net::FaultConfig faults;
  faults.drop_reply = 0.3;
  faults.seed = 7;
  net::FaultInjectingTransport lossy(inner, faults);
  BoardOptions options;
  options.discovery_timeout = std::chrono::microseconds(5000);
  options.discovery_attempts = 6;
  Board board(lossy, kLoopback, options);
  EXPECT_EQ(board.info().firmware, 7u);
  EXPECT_GT(lossy.counters().replies_dropped, 0u);
  // The same seed with a single attempt per read fails.
  test::FakeBoard fake1;
  net::InProcessTransport inner1(fake1);
  net::FaultInjectingTransport lossy1(inner1, faults);
  options.discovery_attempts = 1;
  EXPECT_THROW(Board(lossy1, kLoopback, options), TimeoutError);
}

// A board that answers the broadcasts but not its unicast reads is slow, not misnumbered: the
// message names the node, the timeout and the attempts, without the rotary-switch hint.
TEST(BoardOverFake, SlowUnicastMessageNamesNodeTimeoutAndAttempts) {
  test::FakeBoard fake(2);
  fake.setSilentUnicast(true);
  net::InProcessTransport transport(fake);
  BoardOptions options;
  options.discovery_timeout = std::chrono::microseconds(5000);
  options.discovery_attempts = 2;
  try {
    Board board(transport, kLoopback, options);
    FAIL() << "no exception";
  } catch (const TimeoutError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no reply from node 2 in 5 ms after 2 attempts"), std::string::npos)
        << what;
    EXPECT_EQ(what.find("rotary"), std::string::npos) << what;
  }
  EXPECT_THROW(
      {
        BoardOptions bad;
        bad.discovery_attempts = 0;
        Board board(transport, kLoopback, bad);
      },
      ConfigError);
}

TEST(BoardOverFake, SilentBoardFailsDiscoveryWithTimeoutNamingTheBroadcastRead) {
  test::FakeBoard fake;
  fake.setSilent(true);
  net::InProcessTransport transport(fake);
  try {
    Board board(transport, kLoopback);
    FAIL() << "no exception";
  } catch (const TimeoutError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("broadcast read of VERSION"), std::string::npos) << what;
    EXPECT_NE(what.find("no reply from node 63 in 100 ms after 3 attempts"), std::string::npos)
        << what;
    EXPECT_NE(what.find("127.0.0.1"), std::string::npos) << what;
  }
}

TEST(BoardOverFake, DiscoveryRejectsBoardsThisLibraryCannotDecode) {
  {
    test::FakeBoard fake;
    fake.regs()[proto::board_reg::kFVersion] = 6;
    net::InProcessTransport transport(fake);
    EXPECT_THROW(Board(transport, kLoopback), ProtocolError);
  }
  {
    test::FakeBoard fake;
    fake.regs()[proto::board_reg::kVersion] = 0x12345678;
    net::InProcessTransport transport(fake);
    EXPECT_THROW(Board(transport, kLoopback), ProtocolError);
  }
  {
    test::FakeBoard fake;  // a 4-axis QLA1 board: accepted by the stock host, not by the 60-block
    fake.regs()[proto::board_reg::kVersion] = proto::kHardwareVersionQla1;
    fake.regs()[proto::board_reg::kStatus] = 0x40000000u;
    net::InProcessTransport transport(fake);
    try {
      Board board(transport, kLoopback);
      FAIL() << "no exception";
    } catch (const ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find("4 channels"), std::string::npos) << e.what();
    }
  }
}

TEST(BoardOverModel, RegisterAccessByNameAndByAddress) {
  ModelRig rig;
  Board& b = *rig.board;
  // Discovery's PHY request (PHYCTRL = 0) asked for PHY register 0: {register 0, node = board 0}.
  EXPECT_EQ(b.readQuadlet(BoardReg::kPhyData), 0x000u);
  b.writeQuadlet(BoardReg::kPhyCtrl, 1);  // PHY register 1: the gap count
  EXPECT_EQ(b.readQuadlet(BoardReg::kPhyData), 0x105u);
  EXPECT_EQ(b.readQuadlet(BoardReg::kTimeout), 0x1680u);  // reset value (30 ms)
  b.writeQuadlet(BoardReg::kTimeout, 0x1234);
  EXPECT_EQ(b.readQuadlet(proto::board_reg::kTimeout), 0x1234u);
  EXPECT_EQ(b.readQuadlet(4), 0x44514C41u);
  // Channel registers: idle lines after reset.
  for (int ch = 1; ch <= 8; ++ch) {
    EXPECT_EQ(b.readQuadlet(ch, ChannelReg::kData), 0x00800000u);
    EXPECT_EQ(b.readQuadlet(ch, ChannelReg::kLoad), 0x00800000u);
  }
  EXPECT_EQ(b.readQuadlet(0x0025), b.readQuadlet(2, ChannelReg::kData));
  EXPECT_THROW(b.readQuadlet(0, ChannelReg::kData), ConfigError);
  EXPECT_THROW(b.readQuadlet(9, ChannelReg::kData), ConfigError);
  // Block read of the drop counters: frames received counts every request so far.
  std::array<std::uint32_t, 22> counters{};
  b.readBlock(0x4100, counters.data(), counters.size());
  EXPECT_EQ(counters[0], rig.handler.counters().requests);
  EXPECT_EQ(counters[1], rig.handler.counters().replies - 1);  // not this reply itself
}

TEST(BoardOverModel, PreloadEncoderSetsTheSignedCountAndIsRangeChecked) {
  ModelRig rig;
  Board& b = *rig.board;
  b.preloadEncoder(3, -1000);
  b.preloadEncoder(4, 0x7FFFFF);
  b.preloadEncoder(5, -0x800000);
  EXPECT_EQ(b.readQuadlet(3, ChannelReg::kData), 0x00800000u - 1000);
  EXPECT_EQ(b.readQuadlet(3, ChannelReg::kLoad), 0x00800000u - 1000);
  Feedback fb;
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_EQ(fb.channel[2].count, -1000);
  EXPECT_DOUBLE_EQ(fb.channel[2].position_mm, -1000.0 / 60.0);
  EXPECT_EQ(fb.channel[3].count, 0x7FFFFF);
  EXPECT_EQ(fb.channel[4].count, -0x800000);
  EXPECT_THROW(b.preloadEncoder(3, 0x800000), ConfigError);
  EXPECT_THROW(b.preloadEncoder(3, -0x800001), ConfigError);
  EXPECT_THROW(b.preloadEncoder(0, 0), ConfigError);
  EXPECT_THROW(b.preloadEncoder(9, 0), ConfigError);
}

TEST(BoardOverModel, IndexHomingLoadsThePreloadAtTheIndexEdge) {
  Ramp ramp;
  ramp.p0[1] = 2990;  // channel 2: 10 counts below the index at 3000 (one drum turn)
  ramp.cps[1] = 20000;
  ramp.start = 200000;  // after discovery and arming
  ramp.stop[1] = 3100;
  ModelRig rig(ramp);
  Board& b = *rig.board;
  b.preloadEncoder(2, 500);  // the count becomes 500 now, and the homing preload is 500
  b.armIndexHoming(2);
  IndexStatus s = b.readIndexStatus(2);
  EXPECT_TRUE(s.armed);
  EXPECT_FALSE(s.homed);
  ASSERT_LT(rig.core.cycle(), ramp.start);
  rig.core.advance(ramp.start + 500000 - rig.core.cycle());  // 110 counts take 269k cycles
  s = b.readIndexStatus(2);
  EXPECT_TRUE(s.homed);
  EXPECT_FALSE(s.armed);
  EXPECT_TRUE(s.index_valid);
  EXPECT_EQ(s.index_count, 1);
  Feedback fb;
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  // At the index (position 3000) the count became 500; 100 counts later it is 600.
  EXPECT_EQ(fb.channel[1].count, 600);
  // The latch holds the count of the cycle before the edge: 500 + 9 (2999 - 2990).
  EXPECT_EQ(fb.channel[1].index_latch_count, 509);
  EXPECT_TRUE(fb.channel[1].index_latch_direction);
  EXPECT_EQ(fb.channel[1].index_count, 1);
  b.clearIndex(2);
  s = b.readIndexStatus(2);
  EXPECT_FALSE(s.homed);
  EXPECT_FALSE(s.index_valid);
  EXPECT_EQ(s.index_count, 0);
}

TEST(BoardOverModel, WatchdogPeriodRoundsToTicksAndIsRangeChecked) {
  ModelRig rig;
  Board& b = *rig.board;
  // 10 ms / (256 / 49.152 MHz) = 1920 ticks exactly.
  EXPECT_EQ(b.setWatchdogPeriod(0.010), 1920);
  EXPECT_EQ(b.readQuadlet(BoardReg::kTimeout), 1920u);
  EXPECT_NEAR(b.readWatchdogPeriod(), 0.010, 1e-12);
  EXPECT_EQ(b.setWatchdogPeriod(0.0), 0);
  EXPECT_EQ(b.setWatchdogPeriod(65535 * 256 / kFs), 0xFFFF);
  EXPECT_THROW(b.setWatchdogPeriod(0.35), ConfigError);
  EXPECT_THROW(b.setWatchdogPeriod(-0.001), ConfigError);
  EXPECT_THROW(b.setWatchdogPeriod(1e-6), ConfigError);
  EXPECT_THROW(b.setWatchdogPeriod(std::nan("")), ConfigError);
}

TEST(BoardOverModel, PowerAmpsRelayAndTheWatchdogTimeout) {
  ModelRig rig;
  Board& b = *rig.board;
  b.setWatchdogPeriod(0.001);  // 192 ticks
  b.powerOn();
  b.setRelay(true);
  Feedback fb;
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.power_enabled);
  EXPECT_TRUE(fb.relay_on);
  EXPECT_EQ(fb.amp_enable, 0xF);
  EXPECT_FALSE(fb.watchdog_timeout);
  rig.core.advance(static_cast<std::uint64_t>(0.002 * kFs));  // 2 ms without a write
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.watchdog_timeout);
  EXPECT_EQ(fb.amp_enable, 0);    // forced off
  EXPECT_TRUE(fb.power_enabled);  // power is not changed by the watchdog
  b.powerOn();                    // a power-up command clears the flag
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_FALSE(fb.watchdog_timeout);
  EXPECT_EQ(fb.amp_enable, 0xF);
  b.powerOff();
  b.setRelay(false);
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_FALSE(fb.power_enabled);
  EXPECT_FALSE(fb.relay_on);
  EXPECT_EQ(fb.amp_enable, 0);
}

TEST(BoardOverModel, FeedbackFollowsTheMotionAndAccumulatesBoardTime) {
  Ramp ramp;
  for (int k = 0; k < 8; ++k) ramp.cps[static_cast<std::size_t>(k)] = 1000.0 * (k + 1);
  ramp.cps[7] = -6000.0;
  ramp.start = 20000;
  ModelRig rig(ramp);
  rig.handler.link().idle_cycles_before_request = 49152;  // one read per ms of board time
  Board& b = *rig.board;
  Feedback fb;
  std::uint64_t after_previous = rig.core.cycle();
  const std::size_t frame_bytes = 64;  // 14 Ethernet + 20 IPv4 + 8 UDP + 22 block read
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk) << i;
    ASSERT_TRUE(fb.valid);
    EXPECT_EQ(fb.sequence, static_cast<std::uint64_t>(i + 1));
    // Board time: the decision cycle of this read + 1 (the first timestamp counts from the reset
    // edge, one before cycle 0, as the RTL's does).
    EXPECT_EQ(fb.time_ticks, after_previous + 49152 + frame_bytes + 1) << i;
    EXPECT_DOUBLE_EQ(fb.time_s, static_cast<double>(fb.time_ticks) / kFs);
    after_previous = rig.core.cycle();
    for (int ch = 1; ch <= 8; ++ch) {
      const auto& c = fb.channel[static_cast<std::size_t>(ch - 1)];
      // The count moved from where the channel armed (p0 = 0), 12 cycles of input filter late.
      const std::int64_t expected = ramp.at(ch, fb.time_ticks - 12);
      EXPECT_NEAR(c.count, static_cast<double>(expected), 1) << "read " << i << " channel " << ch;
      EXPECT_DOUBLE_EQ(c.position_mm, c.count / 60.0);
      const double v = ramp.cps[static_cast<std::size_t>(ch - 1)];
      if (std::abs(static_cast<double>(expected)) > 8) {
        // Constant speed: 4/period is high by 3/(P+3)..5/(P+5) (docs/registers.md), < 0.1 %.
        EXPECT_NEAR(c.velocity.velocity_cps, v, 0.002 * std::abs(v))
            << "read " << i << " ch " << ch;
        EXPECT_NEAR(c.velocity_mm_s, v / 60.0, 0.002 * std::abs(v) / 60.0);
        EXPECT_NEAR(c.predicted_mm_s, v / 60.0, 0.01 * std::abs(v) / 60.0);
        EXPECT_FALSE(c.edge_error);
      }
    }
  }
}

TEST(BoardOverFake, FailedReadIsNotANewSample) {
  test::FakeBoard fake;
  net::InProcessTransport transport(fake);
  Board b(transport, kLoopback);
  Feedback fb;
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_EQ(fb.sequence, 1u);
  EXPECT_EQ(fb.time_ticks, 49152u);
  fake.setSilent(true);
  EXPECT_EQ(b.readFeedback(fb), ReadStatus::kTimeout);
  EXPECT_FALSE(fb.valid);
  EXPECT_EQ(fb.read_status, ReadStatus::kTimeout);
  EXPECT_EQ(fb.failures, 1u);
  fake.setSilent(false);
  ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.valid);
  EXPECT_EQ(fb.sequence, 2u);
  EXPECT_EQ(fb.failures, 1u);
  EXPECT_EQ(fb.time_ticks, 2u * 49152u);
  // A block from another board id (STATUS [27:24]) is refused.
  fake.block()[1] = 0x85000000u;
  EXPECT_EQ(b.readFeedback(fb), ReadStatus::kWrongBoard);
  EXPECT_FALSE(fb.valid);
  EXPECT_EQ(fb.failures, 2u);
}

TEST(BoardOverFake, ReadFeedbackDoesNotAllocate) {
  test::FakeBoard fake;
  net::InProcessTransport transport(fake);
  Board b(transport, kLoopback);
  Feedback fb;
  b.readFeedback(fb);  // warm up
  const std::uint64_t before = test::allocationCount();
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(b.readFeedback(fb), ReadStatus::kOk);
  fake.setSilent(true);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(b.readFeedback(fb), ReadStatus::kTimeout);
  EXPECT_EQ(test::allocationCount() - before, 0u);
}

TEST(BoardOverModel, FaultInjectionGivesOnlyFreshSamplesOrAStatus) {
  Ramp ramp;
  ramp.cps.fill(4000.0);  // 4 counts per 1 ms read
  ramp.start = 20000;
  ModelRig rig(ramp);
  rig.handler.link().idle_cycles_before_request = 49152;
  net::FaultConfig faults;
  faults.drop_request = 0.05;
  faults.drop_reply = 0.05;
  faults.duplicate_reply = 0.05;
  faults.reorder_reply = 0.05;
  faults.delay_reply = 0.05;
  faults.delay = std::chrono::microseconds(1500);
  faults.seed = 7;
  net::FaultInjectingTransport faulty(rig.transport, faults);
  BoardOptions options;
  options.board_id = 0;
  options.assign_ip = false;  // the rig's Board already assigned it
  options.feedback_timeout = std::chrono::microseconds(500);
  // Discovery over the faulty link may fail; retry as a caller would.
  std::unique_ptr<Board> b;
  for (int attempt = 0; attempt < 20 && !b; ++attempt) {
    try {
      b = std::make_unique<Board>(faulty, kLoopback, options);
    } catch (const Error&) {
    }
  }
  ASSERT_TRUE(b);
  Feedback fb;
  int valid = 0, invalid = 0;
  std::int32_t last_count = -1;
  std::uint64_t last_sequence = 0;
  for (int i = 0; i < 300; ++i) {
    const ReadStatus s = b->readFeedback(fb);
    if (s == ReadStatus::kOk) {
      ++valid;
      ASSERT_TRUE(fb.valid);
      EXPECT_EQ(fb.sequence, last_sequence + 1);
      last_sequence = fb.sequence;
      // Monotonic motion, 4 counts per read: a stale or duplicated block would not be larger.
      EXPECT_GT(fb.channel[0].count, last_count) << "read " << i;
      last_count = fb.channel[0].count;
    } else {
      ++invalid;
      EXPECT_FALSE(fb.valid);
      EXPECT_EQ(fb.read_status, s);
    }
  }
  EXPECT_EQ(valid + invalid, 300);
  EXPECT_EQ(fb.failures, static_cast<std::uint64_t>(invalid));
  const net::FaultCounters& fc = faulty.counters();
  EXPECT_GT(fc.requests_dropped + fc.replies_dropped + fc.delayed + fc.reordered, 0u);
  EXPECT_GE(static_cast<std::uint64_t>(invalid), fc.requests_dropped);
  EXPECT_GT(valid, 200);
}

}  // namespace
}  // namespace petmoco::board
