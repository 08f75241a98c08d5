// SPDX-License-Identifier: MIT
// RtClient over loopback TCP against a scripted server thread in the test (no simulator).
#include "petmoco/ur/rt_client.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "petmoco/error.hpp"
#include "reference_packets.hpp"

namespace {

using namespace std::chrono_literals;

int listenLoopback(std::uint16_t& port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  port = ntohs(a.sin_port);
  return fd;
}

void sendAll(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k <= 0) return;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
}

TEST(RtClient, DecodesSplitAndGarbledStreamAndSendsCommands) {
  std::uint16_t port = 0;
  const int lfd = listenLoopback(port);
  std::string received;
  std::thread server([&] {
    const int c = ::accept(lfd, nullptr, nullptr);
    ASSERT_GE(c, 0);
    for (int i = 0; i < 10; ++i) {
      const auto p = petmoco::test::build(1116, 50.0 + 0.008 * (i < 5 ? i : i + 1));  // one missed
      // Split every packet into three writes with pauses.
      sendAll(c, p.data(), 3);
      std::this_thread::sleep_for(1ms);
      sendAll(c, p.data() + 3, 500);
      std::this_thread::sleep_for(1ms);
      sendAll(c, p.data() + 503, p.size() - 503);
      if (i == 6) {
        const std::uint8_t junk[] = {0xde, 0xad, 0xbe, 0xef, 0x00};
        sendAll(c, junk, sizeof junk);
      }
    }
    // Read one command line.
    char buf[512];
    const auto deadline = std::chrono::steady_clock::now() + 3s;
    while (received.find('\n') == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
      const ssize_t k = ::recv(c, buf, sizeof buf, 0);
      if (k <= 0) break;
      received.append(buf, static_cast<std::size_t>(k));
    }
    ::close(c);
  });

  petmoco::ur::RtClientConfig cfg;
  cfg.port = port;
  petmoco::ur::RtClient client(cfg);
  client.connect();
  ASSERT_TRUE(client.connected());
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (client.stats().packets < 10 && std::chrono::steady_clock::now() < deadline) {
    client.waitForState(100ms);
  }
  EXPECT_EQ(client.stats().packets, 10u);
  EXPECT_EQ(client.stats().missed_cycles, 1u);
  EXPECT_EQ(client.stats().garbage_bytes, 5u);
  EXPECT_EQ(client.stats().resyncs, 1u);
  EXPECT_EQ(client.latest().version, petmoco::ur::RtVersion::kV3_10);
  EXPECT_NEAR(client.latest().time_s, 50.0 + 0.008 * 10, 1e-12);

  petmoco::ur::SpeedL cmd;
  cmd.twist = {0.05, 0, 0, 0, 0, 0};
  cmd.acceleration = 1.0;
  cmd.time_s = 0.1;
  EXPECT_TRUE(client.send(cmd));
  server.join();
  EXPECT_EQ(received, std::string(client.lastLine()));
  EXPECT_EQ(received,
            "speedl([0.050000,0.000000,0.000000,0.000000,0.000000,0.000000],1.000000,0.100000)\n");

  // The server closed: the client notices and counts it.
  for (int i = 0; i < 20 && client.connected(); ++i) client.waitForState(50ms);
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().disconnects, 1u);
  EXPECT_FALSE(client.send(cmd));
  ::close(lfd);
}

TEST(RtClient, RefusedConnectionThrowsNetworkError) {
  std::uint16_t port = 0;
  const int lfd = listenLoopback(port);
  ::close(lfd);  // nothing listens there now
  petmoco::ur::RtClientConfig cfg;
  cfg.port = port;
  petmoco::ur::RtClient client(cfg);
  EXPECT_THROW(client.connect(), petmoco::NetworkError);
  cfg.host = "no-such-host.invalid";
  petmoco::ur::RtClient unresolved(cfg);
  EXPECT_THROW(unresolved.connect(), petmoco::NetworkError);
}

// A peer that streams bytes without pause, junk or valid packets, cannot hold waitForState past
// its deadline (it used to return only when the bytes stopped).
TEST(RtClient, WaitForStateHonoursItsDeadlineUnderAnEndlessStream) {
  for (const bool valid : {false, true}) {
    std::uint16_t port = 0;
    const int lfd = listenLoopback(port);
    std::atomic<bool> stop{false};
    std::thread server([&] {
      const int c = ::accept(lfd, nullptr, nullptr);
      if (c < 0) return;
      std::vector<std::uint8_t> chunk(64 * 1024, 0x5a);  // never a packet header
      if (valid) {
        chunk.clear();
        for (int i = 0; i < 50; ++i) {
          const auto p = petmoco::test::build(1116, 1.0 + 0.008 * i);
          chunk.insert(chunk.end(), p.begin(), p.end());
        }
      }
      const auto end = std::chrono::steady_clock::now() + 8s;
      while (!stop.load() && std::chrono::steady_clock::now() < end) {
        sendAll(c, chunk.data(), chunk.size());
      }
      ::close(c);
    });
    petmoco::ur::RtClientConfig cfg;
    cfg.port = port;
    petmoco::ur::RtClient client(cfg);
    client.connect();
    std::this_thread::sleep_for(50ms);  // let the stream fill the socket buffers
    const auto t0 = std::chrono::steady_clock::now();
    const bool got = client.waitForState(200ms);
    const auto elapsed = std::chrono::steady_clock::now() - t0;
    stop = true;
    client.close();
    server.join();
    ::close(lfd);
    EXPECT_EQ(got, valid);
    // 200 ms plus scheduling slack on a loaded machine; the stream itself lasts 8 s.
    const double elapsed_s = std::chrono::duration<double>(elapsed).count();
    EXPECT_LT(elapsed_s, 1.5) << (valid ? "valid" : "junk") << " stream held waitForState for "
                              << elapsed_s << " s";
  }
}

}  // namespace
