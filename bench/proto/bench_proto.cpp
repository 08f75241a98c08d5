// SPDX-License-Identifier: MIT
// petmoco::proto / ::net benchmarks: 60-quadlet feedback encode/decode (goal < 200 ns), the CRC,
// reply decode, and a whole block read over the in-process transport and loopback UDP, with heap
// allocations per call counted by the tests' counting operator new (tests/support, goal 0).
#include <benchmark/benchmark.h>
#include <netinet/in.h>

#include "petmoco/net/client.hpp"
#include "petmoco/net/udp_transport.hpp"
#include "petmoco/proto/crc.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/rt_block.hpp"
#include "support/alloc_counter.hpp"
#include "support/udp_responder.hpp"

namespace {

using namespace petmoco;

// Reports heap allocations per iteration of the timed loop.
class AllocationCounter {
 public:
  // Counted per thread, so that the UDP responder thread's own work is not charged to the client.
  explicit AllocationCounter(benchmark::State& state)
      : state_(state), start_(test::allocationCount()) {}
  ~AllocationCounter() {
    const auto n = test::allocationCount() - start_;
    state_.counters["allocs_per_call"] =
        benchmark::Counter(static_cast<double>(n) / static_cast<double>(state_.iterations()));
  }

 private:
  benchmark::State& state_;
  std::uint64_t start_;
};

proto::FeedbackRaw sampleFeedback() {
  proto::FeedbackRaw fb;
  fb.timestamp = 49152;
  fb.status = 0x80000000u;
  fb.digital_in = 0x0F0F0000u;
  fb.temperature = 0x00003A3Bu;
  fb.num_channels = 8;
  fb.has_index_latch = true;
  for (std::size_t ch = 0; ch < 8; ++ch) {
    auto& c = fb.channel[ch];
    const auto k = static_cast<std::uint32_t>(ch);
    c.adc = 0x80008000u + k;
    c.position = 0x00800000u + 100 * k;
    c.period = 0x40001000u + k;
    c.qtr1 = 0x40000400u + k;
    c.qtr5 = 0x40000401u + k;
    c.run = 0x00000100u + k;
    c.index_latch = 0x12800000u + k;
  }
  return fb;
}

void BM_EncodePetmocoBlock(benchmark::State& state) {
  const proto::FeedbackRaw fb = sampleFeedback();
  std::uint8_t buf[proto::kPetmocoBlockBytes];
  AllocationCounter allocs(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(fb);
    const auto r = proto::encodePetmocoBlock(buf, sizeof(buf), fb);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodePetmocoBlock);

void BM_DecodePetmocoBlock(benchmark::State& state) {
  std::uint8_t buf[proto::kPetmocoBlockBytes];
  proto::encodePetmocoBlock(buf, sizeof(buf), sampleFeedback());
  proto::FeedbackRaw fb;
  AllocationCounter allocs(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(buf);
    const auto e = proto::decodePetmocoBlock(buf, sizeof(buf), fb);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(fb);
  }
}
BENCHMARK(BM_DecodePetmocoBlock);

void BM_Crc1394(benchmark::State& state) {
  std::uint8_t buf[proto::kMaxBlockBytes] = {};
  for (std::size_t i = 0; i < sizeof(buf); ++i) buf[i] = static_cast<std::uint8_t>(i * 7);
  const auto n = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(buf);
    benchmark::DoNotOptimize(proto::crc1394(buf, n));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_Crc1394)->Arg(16)->Arg(240);

// Board side: the 60-quadlet block reply with and without CRCs (Rev 7 sends zeros).
void BM_EncodeFeedbackReply(benchmark::State& state) {
  const proto::FeedbackRaw fb = sampleFeedback();
  const auto crc = state.range(0) != 0 ? proto::CrcFill::kCompute : proto::CrcFill::kZero;
  std::uint8_t block[proto::kPetmocoBlockBytes];
  std::uint8_t out[proto::kMaxDatagramSize];
  proto::ReplyHeader h;
  proto::ExtraData extra;
  AllocationCounter allocs(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(fb);
    proto::encodePetmocoBlock(block, sizeof(block), fb);
    const auto r =
        proto::encodeBlockResponse(out, sizeof(out), h, block, sizeof(block), extra, crc);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.SetLabel(state.range(0) != 0 ? "crc" : "zero crc");
}
BENCHMARK(BM_EncodeFeedbackReply)->Arg(0)->Arg(1);

// Host side: decode the 272-byte reply datagram and the block inside it.
void BM_DecodeFeedbackReply(benchmark::State& state) {
  std::uint8_t block[proto::kPetmocoBlockBytes];
  proto::encodePetmocoBlock(block, sizeof(block), sampleFeedback());
  std::uint8_t dgram[proto::kMaxDatagramSize];
  const auto r = proto::encodeBlockResponse(dgram, sizeof(dgram), proto::ReplyHeader{}, block,
                                            sizeof(block), proto::ExtraData{});
  proto::Reply reply;
  proto::FeedbackRaw fb;
  AllocationCounter allocs(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(dgram);
    proto::decodeReply(dgram, r.size, reply);
    const auto e = proto::decodePetmocoBlock(reply.data, reply.length, fb);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(fb);
  }
}
BENCHMARK(BM_DecodeFeedbackReply);

// A simulated board answering block reads of the feedback block.
class FeedbackBoard final : public net::DatagramHandler {
 public:
  FeedbackBoard() { proto::encodePetmocoBlock(block_, sizeof(block_), sampleFeedback()); }
  void handle(const std::uint8_t* request, std::size_t size, net::Destination,
              net::ReplyBuffer& reply) noexcept override {
    proto::Request req;
    reply.size = 0;
    if (proto::decodeRequest(request, size, req) != proto::CodecError::kOk ||
        req.tcode != proto::Tcode::kBlockRead) {
      return;
    }
    reply.size =
        proto::encodeBlockResponse(reply.data, reply.capacity, proto::replyHeaderFor(req, 0),
                                   block_, req.length, proto::ExtraData{}, proto::CrcFill::kCompute)
            .size;
  }

 private:
  std::uint8_t block_[proto::kPetmocoBlockBytes];
};

// Whole real-time read: encode BREAD, board decodes and replies, client matches and the feedback
// block is decoded. Both sides of the codec are in the loop.
void BM_ClientReadFeedbackInProcess(benchmark::State& state) {
  FeedbackBoard board;
  net::InProcessTransport transport(board);
  net::Client client(transport);
  proto::FeedbackRaw fb;
  AllocationCounter allocs(state);
  for (auto _ : state) {
    const std::uint8_t* data = nullptr;
    if (client.readBlockRaw(0, 0, proto::kPetmocoBlockBytes, data) != net::Status::kOk) {
      state.SkipWithError("read failed");
      break;
    }
    proto::decodePetmocoBlock(data, proto::kPetmocoBlockBytes, fb);
    benchmark::DoNotOptimize(fb);
  }
}
BENCHMARK(BM_ClientReadFeedbackInProcess);

// Real-time read over loopback UDP (two processes' worth of syscalls, thread wake-ups included).
void BM_ClientReadFeedbackUdpLoopback(benchmark::State& state) {
  FeedbackBoard board;  // on a loopback UDP socket, served by a thread
  test::UdpServer server(board, INADDR_LOOPBACK);
  net::UdpConfig config;
  config.server_ip = "127.0.0.1";
  config.server_port = server.port();
  config.local_ip = "127.0.0.1";
  net::UdpTransport transport(config);
  net::ClientConfig cc;
  cc.timeout = std::chrono::microseconds(20000);
  net::Client client(transport, cc);
  proto::FeedbackRaw fb;
  std::uint64_t failed = 0;
  {
    AllocationCounter allocs(state);
    for (auto _ : state) {
      const std::uint8_t* data = nullptr;
      if (client.readBlockRaw(0, 0, proto::kPetmocoBlockBytes, data) != net::Status::kOk) {
        ++failed;
        continue;
      }
      proto::decodePetmocoBlock(data, proto::kPetmocoBlockBytes, fb);
      benchmark::DoNotOptimize(fb);
    }
  }
  state.counters["timeouts"] = static_cast<double>(failed);
}
BENCHMARK(BM_ClientReadFeedbackUdpLoopback)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
