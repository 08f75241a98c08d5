// SPDX-License-Identifier: MIT
// The per-cycle path (decode, framing, missed cycles, command formatting, the socket client's
// waitForState/send) does not allocate: counted by the tests' counting operator new
// (tests/support).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "petmoco/ur/rt_client.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ur/tcp_stream.hpp"
#include "reference_packets.hpp"
#include "rtde_fake_stream.hpp"
#include "rtde_reference_packages.hpp"
#include "support/alloc_counter.hpp"

namespace {

using petmoco::test::allocationCountAllThreads;

TEST(UrNoAllocation, StreamDecodeAndFormatDoNotAllocate) {
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 50; ++i) {
    const auto p = petmoco::test::build(1140, 1.0 + 0.008 * (i % 10 == 9 ? i + 1 : i));
    bytes.insert(bytes.end(), p.begin(), p.end());
    if (i % 7 == 0) bytes.push_back(0x55);
  }
  petmoco::ur::RtStream stream;
  petmoco::ur::ConnectionStats stats;
  char line[256];
  petmoco::ur::SpeedL s;
  s.twist = {0.01, 0.02, -0.03, 0.1, 0.0, 0.2};
  const auto before = allocationCountAllThreads();
  std::size_t n = 0;
  for (std::size_t i = 0; i < bytes.size(); i += 333) {
    n += stream.feed(bytes.data() + i, std::min<std::size_t>(333, bytes.size() - i), stats);
    n += petmoco::ur::formatCommand(s, {}, {}, line, sizeof line).length;
    n += petmoco::ur::formatCommand(petmoco::ur::StopL{}, {}, {}, line, sizeof line).length;
  }
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_EQ(stats.packets, 50u);
  EXPECT_GT(stats.resyncs, 0u);
  EXPECT_GT(n, 0u);
}

TEST(UrNoAllocation, SocketClientCycleDoesNotAllocate) {
  const int lfd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(lfd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(lfd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(lfd, reinterpret_cast<sockaddr*>(&a), &len);
  petmoco::ur::RtClientConfig cfg;
  cfg.port = ntohs(a.sin_port);
  petmoco::ur::RtClient client(cfg);
  client.connect();  // set-up: may allocate
  const int peer = ::accept(lfd, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  std::vector<std::vector<std::uint8_t>> packets;
  for (int i = 0; i < 20; ++i) packets.push_back(petmoco::test::build(1060, 2.0 + 0.008 * i));
  petmoco::ur::SpeedL s;
  s.twist = {0.01, 0, 0, 0, 0, 0};
  char sink[4096];
  const auto before = allocationCountAllThreads();
  for (const auto& p : packets) {
    ASSERT_EQ(::send(peer, p.data(), p.size(), 0), static_cast<ssize_t>(p.size()));
    ASSERT_TRUE(client.waitForState(std::chrono::milliseconds(500)));
    ASSERT_TRUE(client.send(s));
    ASSERT_GT(::recv(peer, sink, sizeof sink, 0), 0);
  }
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_EQ(client.stats().packets, 20u);
  ::close(peer);
  ::close(lfd);
}

// The RTDE client's cycle (data packages in, command registers out) over an in-memory stream and
// over a TCP socket.
std::vector<std::uint8_t> rtdeReply(const std::vector<std::uint8_t>& p) {
  namespace ref = petmoco::test::rtde_ref;
  switch (p[2]) {
    case ref::kV:
      return ref::acceptReply(ref::kV, true);
    case ref::kv:
      return ref::urControlVersion(5, 10, 0, 0);
    case ref::kO:
      return ref::setupReply(ref::kO, 1,
                             "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,"
                             "VECTOR6D,VECTOR6D,UINT64,VECTOR6D,INT32,VECTOR6INT32,INT32,INT32,"
                             "DOUBLE,UINT32,INT32");
    case ref::kI:
      return ref::setupReply(ref::kI, 1,
                             "INT32,INT32,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,"
                             "DOUBLE,DOUBLE,DOUBLE");
    case ref::kS:
      return ref::acceptReply(ref::kS, true);
    default:
      return {};
  }
}

std::vector<std::uint8_t> rtdeState(double t) {
  petmoco::test::rtde_ref::Package p(petmoco::test::rtde_ref::kU);
  p.u8(1).f64(t);
  for (int i = 0; i < 48; ++i) p.f64(0.01 * i);
  p.u64(0);
  for (int i = 0; i < 6; ++i) p.f64(30.0);
  p.i32(7);
  for (int i = 0; i < 6; ++i) p.i32(253);
  p.i32(1).i32(1).f64(1.0).u32(2).i32(0);
  return p.finish();
}

TEST(UrNoAllocation, RtdeClientCycleDoesNotAllocate) {
  petmoco::test::FakeRtdeStream stream;
  stream.responder = rtdeReply;
  petmoco::ur::RtdeClient client(stream);
  client.setup();  // set-up: may allocate
  stream.responder = nullptr;
  std::vector<std::vector<std::uint8_t>> states;
  for (int i = 0; i < 50; ++i) states.push_back(rtdeState(1.0 + 0.002 * i));
  petmoco::ur::SpeedL s;
  s.twist = {0.01, 0, 0, 0, 0, 0.02};
  stream.setChunk(100);  // split reads
  const auto before = allocationCountAllThreads();
  for (const auto& p : states) {
    stream.push(p);
    while (!client.waitForState(std::chrono::microseconds(0))) {
    }
    ASSERT_TRUE(client.send(s));
    ASSERT_TRUE(client.send(petmoco::ur::StopL{}));
    stream.fromClient().clear();
  }
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_EQ(client.stats().packets, 50u);
}

TEST(UrNoAllocation, RtdeClientOverTcpDoesNotAllocate) {
  const int lfd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(lfd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(lfd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(lfd, reinterpret_cast<sockaddr*>(&a), &len);
  petmoco::ur::TcpStream tcp;
  tcp.connect("127.0.0.1", ntohs(a.sin_port), std::chrono::milliseconds(1000));
  const int peer = ::accept(lfd, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  // The peer answers the five set-up requests from a thread-free script: read each, reply.
  petmoco::ur::RtdeClient client(tcp);
  std::thread server([&] {
    std::vector<std::uint8_t> buf;
    std::uint8_t chunk[4096];
    int answered = 0;
    while (answered < 5) {
      const ssize_t k = ::recv(peer, chunk, sizeof chunk, 0);
      if (k <= 0) return;
      buf.insert(buf.end(), chunk, chunk + k);
      while (buf.size() >= 3 && buf.size() >= ((std::size_t{buf[0]} << 8) | buf[1])) {
        const std::size_t n = (std::size_t{buf[0]} << 8) | buf[1];
        const std::vector<std::uint8_t> p(buf.begin(), buf.begin() + static_cast<long>(n));
        buf.erase(buf.begin(), buf.begin() + static_cast<long>(n));
        const auto r = rtdeReply(p);
        ::send(peer, r.data(), r.size(), 0);
        ++answered;
      }
    }
  });
  client.setup();
  server.join();
  std::vector<std::vector<std::uint8_t>> states;
  for (int i = 0; i < 20; ++i) states.push_back(rtdeState(2.0 + 0.002 * i));
  petmoco::ur::SpeedL s;
  s.twist = {0.01, 0, 0, 0, 0, 0};
  char sink[4096];
  const auto before = allocationCountAllThreads();
  for (const auto& p : states) {
    ASSERT_EQ(::send(peer, p.data(), p.size(), 0), static_cast<ssize_t>(p.size()));
    ASSERT_TRUE(client.waitForState(std::chrono::milliseconds(500)));
    ASSERT_TRUE(client.send(s));
    ASSERT_GT(::recv(peer, sink, sizeof sink, 0), 0);
  }
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_EQ(client.stats().packets, 20u);
  ::close(peer);
  ::close(lfd);
}

}  // namespace
