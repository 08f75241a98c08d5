// SPDX-License-Identifier: MIT
// Fuzz target: a whole pcap file through libpcap (nanosecond precision) into petmoco-capture's
// analysis, as `petmoco-capture -r` reads it.
#include <pcap/pcap.h>

#include <sstream>

#include "analyzer.hpp"
#include "fuzz_target.hpp"

namespace {

struct State {
  petmoco::capture::Analyzer* analyzer;
  int link;
};

void onPacket(unsigned char* user, const pcap_pkthdr* h, const unsigned char* bytes) {
  auto* s = reinterpret_cast<State*>(user);
  const std::int64_t t_ns = static_cast<std::int64_t>(h->ts.tv_sec) * 1000000000 +
                            static_cast<std::int64_t>(h->ts.tv_usec);
  s->analyzer->frame(s->link, t_ns, bytes, h->caplen);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = petmoco::fuzz::writeScratch(data, size, ".pcap");
  char err[PCAP_ERRBUF_SIZE] = {};
  pcap_t* handle =
      pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
  if (handle == nullptr) return 0;
  std::ostringstream out;
  petmoco::capture::Analyzer analyzer(out, petmoco::capture::Format::kJsonl, true, 1394, 20000.0);
  State state{&analyzer, pcap_datalink(handle)};
  pcap_dispatch(handle, 10000, onPacket, reinterpret_cast<unsigned char*>(&state));
  analyzer.finish();
  pcap_close(handle);
  return 0;
}
