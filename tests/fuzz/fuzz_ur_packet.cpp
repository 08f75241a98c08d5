// SPDX-License-Identifier: MIT
// Fuzz target: the UR real-time packet decoder and the stream framer. The first byte picks how
// the rest is cut into reads; decoding never throws and the state stays consistent.
#include <cstdlib>

#include "fuzz_target.hpp"
#include "petmoco/ur/connection.hpp"
#include "petmoco/ur/rt_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace petmoco::ur;
  RobotState state;
  decodeRtPacket(data, size, state, RtVersion::kUnknown);
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0];
  RtStream stream;
  ConnectionStats stats;
  std::size_t decoded = 0;
  for (std::size_t at = 1; at < size; at += chunk) {
    decoded += stream.feed(data + at, std::min(chunk, size - at), stats);
  }
  if (decoded != stats.packets) std::abort();
  if (stats.bytes_received != size - 1) std::abort();
  return 0;
}
