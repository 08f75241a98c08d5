// SPDX-License-Identifier: MIT
// Fuzz target: petmoco-capture's analysis of captured frames. The first byte picks the link
// type; the rest is a series of frames, each preceded by a 2-byte big-endian length; each frame
// gets a time stamp that may go backwards. Counters stay consistent, output is written.
#include <array>
#include <cstdlib>
#include <sstream>

#include "analyzer.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // DLT_NULL, EN10MB, RAW (12, 14, 101), LOOP, LINUX_SLL, LINUX_SLL2, IPV4 and one unknown.
  constexpr std::array<int, 10> kLinks = {0, 1, 12, 14, 101, 108, 113, 276, 228, 147};
  const int link = kLinks[data[0] % kLinks.size()];
  std::ostringstream out;
  petmoco::capture::Analyzer analyzer(out, static_cast<petmoco::capture::Format>(data[0] % 3), true,
                                      1394, 20000.0);
  std::size_t at = 1;
  std::int64_t t_ns = 1'700'000'000'000'000'000;
  std::uint64_t frames = 0;
  while (at + 2 <= size) {
    const std::size_t n = std::min<std::size_t>((data[at] << 8) | data[at + 1], size - at - 2);
    t_ns += (data[at] & 1) != 0 ? -1000 : 30000;
    analyzer.frame(link, t_ns, data + at + 2, n);
    ++frames;
    at += 2 + n;
  }
  analyzer.finish();
  const auto& s = analyzer.summary();
  if (s.frames != frames || s.answered != s.rtt_ns.size()) std::abort();
  for (const std::int64_t rtt : s.rtt_ns) {
    if (rtt < 0) std::abort();  // backwards time stamps are reordering, never a round trip
  }
  return 0;
}
