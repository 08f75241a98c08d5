// SPDX-License-Identifier: MIT
// petmoco-vboard over loopback UDP: quadlet and 60-quadlet block read round trips (p50/p99) with
// the host transport (petmoco::net), per backend, against a trivial responder for reference, and
// the board's real-time factor while it answers 1 kHz block reads.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "petmoco/net/client.hpp"
#include "petmoco/net/udp_transport.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/simnet/eth_frame.hpp"
#include "vboard.hpp"

namespace {

using BackendKind = petmoco::cosim::Firmware;
using SteadyClock = std::chrono::steady_clock;

/// A VirtualBoard on 127.0.0.1, ephemeral port, running on its own thread.
class RunningBoard {
 public:
  explicit RunningBoard(BackendKind kind) {
    petmoco::vboard::VboardConfig cfg;
    cfg.backend = kind;
    cfg.port = 0;
    cfg.broadcast_ip = "none";
    cfg.stimulus = std::make_shared<petmoco::vboard::SineStimulus>(
        std::vector<double>{2, 4, 6, 8, 10, 12, 14, 16}, std::vector<double>{2.0}, 120.0);
    board_ = std::make_unique<petmoco::vboard::VirtualBoard>(cfg);
    thread_ = std::thread([this] { board_->run(stop_); });
  }
  ~RunningBoard() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() const { return board_->port(); }
  const petmoco::vboard::VboardStats& stats() const { return board_->stats(); }  // after stop()

 private:
  std::unique_ptr<petmoco::vboard::VirtualBoard> board_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The smallest possible board: answers every quadlet read with a canned 28-byte reply and every
/// block read with the right length, on a thread (the loopback + client cost without any core).
class TrivialResponder {
 public:
  TrivialResponder() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { loop(); });
  }
  ~TrivialResponder() {
    stop_.store(true);
    thread_.join();
    ::close(fd_);
  }
  std::uint16_t port() const { return port_; }

 private:
  void loop() {
    std::uint8_t in[2048], out[2048];
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd_, in, sizeof in, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 18) continue;
      const std::uint32_t tcode = (in[5] >> 4) & 0xF;
      std::size_t size = 0;
      std::fill(out, out + sizeof out, std::uint8_t{0});
      out[0] = 0xFF;
      out[1] = 0xD0;
      out[2] = in[4];  // tl
      out[4] = 0xFF;
      out[5] = 0xC0;
      if (tcode == 4) {
        out[3] = 0x60;
        size = 28;
      } else if (tcode == 5 && n >= 22) {
        const std::size_t nbytes = static_cast<std::size_t>(in[14]) << 8 | in[15];
        out[3] = 0x70;
        out[12] = in[14];
        out[13] = in[15];
        size = std::min<std::size_t>(32 + nbytes, sizeof out);
      } else {
        continue;
      }
      ::sendto(fd_, out, size, 0, reinterpret_cast<sockaddr*>(&from), len);
    }
  }
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Percentiles {
  double p50 = 0, p99 = 0;
};
Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  return {at(0.50), at(0.99)};
}

/// Round trips of `nquads`-quadlet reads (1 = quadlet read) against a server on `port`.
void roundTrips(benchmark::State& state, std::uint16_t port, std::size_t nquads) {
  petmoco::net::UdpConfig ucfg;
  ucfg.server_ip = "127.0.0.1";
  ucfg.server_port = port;
  petmoco::net::UdpTransport transport(ucfg);
  petmoco::net::ClientConfig ccfg;
  ccfg.timeout = std::chrono::milliseconds(200);
  petmoco::net::Client client(transport, ccfg);
  std::vector<double> us;
  us.reserve(100000);
  std::uint32_t q[60] = {};
  std::uint64_t failures = 0;
  double core_cycles = 0;
  for (auto _ : state) {
    const auto t0 = SteadyClock::now();
    const auto st =
        nquads == 1 ? client.readQuadlet(0, 4, q[0]) : client.readBlock(0, 0, q, nquads);
    us.push_back(std::chrono::duration<double, std::micro>(SteadyClock::now() - t0).count());
    if (st != petmoco::net::Status::kOk) ++failures;
    benchmark::DoNotOptimize(q[0]);
    // Cycles from the request's first byte to the reply's extra data, as the board reports them.
    core_cycles += client.lastExtraData().total_ticks;
  }
  const auto p = percentiles(us);
  state.counters["p50_us"] = p.p50;
  state.counters["p99_us"] = p.p99;
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["core_total_cycles"] =
      core_cycles / static_cast<double>(std::max<std::size_t>(us.size(), 1));
}

void BM_QuadletReadRoundTrip(benchmark::State& state, BackendKind kind) {
  RunningBoard board(kind);
  roundTrips(state, board.port(), 1);
}
void BM_Block60ReadRoundTrip(benchmark::State& state, BackendKind kind) {
  RunningBoard board(kind);
  roundTrips(state, board.port(), 60);
}
void BM_QuadletReadRoundTripTrivialResponder(benchmark::State& state) {
  TrivialResponder r;
  roundTrips(state, r.port(), 1);
}
void BM_Block60ReadRoundTripTrivialResponder(benchmark::State& state) {
  TrivialResponder r;
  roundTrips(state, r.port(), 60);
}

/// The board's real-time factor (simulated / wall time) over 2 s of 60-quadlet block reads sent
/// on a 1 ms schedule, with the latency of those reads and the schedule slips (reads that ended
/// after the next one's start time). The schedule is absolute (read k starts at k ms, or at once
/// if that has passed): a slip is caught up without drift, so every run sends 2000 reads. The
/// board's pacing figures (vboard.hpp): the worst and the final lag behind wall time, and the
/// catch-up at the stop that the real-time factor includes.
void BM_RealTimeFactorAt1kHzBlockReads(benchmark::State& state, BackendKind kind) {
  for (auto _ : state) {
    RunningBoard board(kind);
    petmoco::net::UdpConfig ucfg;
    ucfg.server_ip = "127.0.0.1";
    ucfg.server_port = board.port();
    petmoco::net::UdpTransport transport(ucfg);
    petmoco::net::ClientConfig ccfg;
    ccfg.timeout = std::chrono::milliseconds(200);
    petmoco::net::Client client(transport, ccfg);
    std::vector<double> us;
    std::uint32_t q[60] = {};
    std::uint64_t failures = 0, slips = 0;
    const auto start = SteadyClock::now();
    auto next = start;
    while (next < start + std::chrono::seconds(2)) {
      std::this_thread::sleep_until(next);
      const auto t0 = SteadyClock::now();
      if (client.readBlock(0, 0, q, 60) != petmoco::net::Status::kOk) ++failures;
      const auto t1 = SteadyClock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      next += std::chrono::milliseconds(1);
      if (t1 > next) ++slips;
    }
    board.stop();
    const auto p = percentiles(us);
    const auto& s = board.stats();
    state.counters["rtf"] = s.realTimeFactor();
    state.counters["Mcycles_per_s"] = static_cast<double>(s.cycles) / s.wall_s / 1e6;
    state.counters["reads"] = static_cast<double>(us.size());
    state.counters["failures"] = static_cast<double>(failures);
    state.counters["slips"] = static_cast<double>(slips);
    state.counters["p50_us"] = p.p50;
    state.counters["p99_us"] = p.p99;
    state.counters["busy_pct"] = 100.0 * s.busy_s / s.wall_s;
    // Pacing (late starts) against cost: how far the board fell behind wall time at worst, and
    // at the stop (what the real-time factor misses).
    state.counters["max_lag_ms"] = 1e3 * s.max_lag_s;
    state.counters["final_lag_ms"] = 1e3 * s.final_lag_s;
    state.counters["catch_up_ms"] = 1e3 * s.catch_up_s;
  }
}

/// The backend alone, no sockets: idle cycles per second (what bounds the real-time factor).
void BM_BackendIdleCycles(benchmark::State& state, BackendKind kind) {
  auto stim = std::make_shared<petmoco::vboard::SineStimulus>(
      std::vector<double>{2, 4, 6, 8, 10, 12, 14, 16}, std::vector<double>{2.0}, 120.0);
  petmoco::vboard::StimulusLines lines(stim, {});
  auto backend = petmoco::cosim::makeBoardStepper(kind, 0, lines, 1);
  for (auto _ : state) backend->advance(4096);
  state.counters["cycles_per_s"] = benchmark::Counter(
      4096.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The backend alone: one UDP frame in (a quadlet read, or a 60-quadlet block read) until the
/// core is idle again, no sockets; reports the simulated cycles each takes.
void BM_BackendExchange(benchmark::State& state, BackendKind kind, std::size_t nquads) {
  auto stim = std::make_shared<petmoco::vboard::SineStimulus>(
      std::vector<double>{2, 4, 6, 8, 10, 12, 14, 16}, std::vector<double>{2.0}, 120.0);
  petmoco::vboard::StimulusLines lines(stim, {});
  auto backend = petmoco::cosim::makeBoardStepper(kind, 0, lines, 1);
  std::uint8_t req[64];
  petmoco::proto::RequestHeader h;
  h.address = nquads == 1 ? 4 : 0;
  const auto enc = nquads == 1 ? petmoco::proto::encodeQuadRead(req, sizeof req, h)
                               : petmoco::proto::encodeBlockRead(req, sizeof req, h, 4 * nquads);
  const auto frame = petmoco::simnet::padded(petmoco::simnet::udpFrame(
      petmoco::simnet::boardMac(0), {0x02, 0, 0, 0, 0, 1}, petmoco::simnet::ip4(127, 0, 0, 1),
      petmoco::simnet::ip4(127, 0, 0, 1), 40000, 1394,
      std::vector<std::uint8_t>(req, req + enc.size)));
  std::vector<petmoco::cosim::CoreFrame> replies;
  std::uint64_t cycles = 0, n = 0, bad = 0;
  for (auto _ : state) {
    replies.clear();
    const auto c = backend->cycle();
    backend->exchange(frame.data(), frame.size(), replies);
    cycles += backend->cycle() - c;
    ++n;
    if (replies.size() != 1) ++bad;
  }
  state.counters["cycles_per_exchange"] = static_cast<double>(cycles) / static_cast<double>(n);
  state.counters["no_reply"] = static_cast<double>(bad);
}

BENCHMARK_CAPTURE(BM_BackendIdleCycles, rtl, BackendKind::kRtl)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_BackendIdleCycles, ref, BackendKind::kModel)->MinTime(1.0);
BENCHMARK_CAPTURE(BM_BackendExchange, rtl_quadlet, BackendKind::kRtl, 1)
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_BackendExchange, ref_quadlet, BackendKind::kModel, 1)
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_BackendExchange, rtl_block60, BackendKind::kRtl, 60)
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_BackendExchange, ref_block60, BackendKind::kModel, 60)
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_QuadletReadRoundTrip, rtl, BackendKind::kRtl)->MinTime(2.0)->UseRealTime();
BENCHMARK_CAPTURE(BM_QuadletReadRoundTrip, ref, BackendKind::kModel)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_QuadletReadRoundTripTrivialResponder)->MinTime(1.0)->UseRealTime();
BENCHMARK_CAPTURE(BM_Block60ReadRoundTrip, rtl, BackendKind::kRtl)->MinTime(2.0)->UseRealTime();
BENCHMARK_CAPTURE(BM_Block60ReadRoundTrip, ref, BackendKind::kModel)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Block60ReadRoundTripTrivialResponder)->MinTime(1.0)->UseRealTime();
BENCHMARK_CAPTURE(BM_RealTimeFactorAt1kHzBlockReads, rtl, BackendKind::kRtl)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RealTimeFactorAt1kHzBlockReads, ref, BackendKind::kModel)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
