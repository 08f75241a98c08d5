// SPDX-License-Identifier: MIT
// petmoco-capture's analysis: frames -> IPv4/UDP -> protocol decode, request/reply pairing,
// summary.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

namespace petmoco::capture {

enum class Format { kText, kCsv, kJsonl };

struct Summary {
  std::uint64_t frames = 0;        ///< frames seen (after the capture filter)
  std::uint64_t not_protocol = 0;  ///< not IPv4/UDP to or from the protocol port
  std::uint64_t fragments = 0;     ///< IPv4 fragments (not reassembled)
  std::uint64_t requests = 0;
  std::uint64_t reads = 0;
  std::uint64_t writes = 0;
  std::uint64_t replies = 0;
  std::uint64_t answered = 0;    ///< reads paired with their first reply
  std::uint64_t lost = 0;        ///< reads never answered (or superseded by a reuse of their label)
  std::uint64_t duplicates = 0;  ///< further replies to a read already answered
  std::uint64_t unmatched = 0;   ///< valid replies that answer no read seen
  std::uint64_t late = 0;        ///< answered, but after the --timeout
  std::uint64_t extra_only = 0;  ///< 8-byte replies (board dropped the request)
  std::uint64_t malformed = 0;   ///< protocol port but undecodable
  /// Replies time-stamped before their request (capture reordering): not round trips.
  std::uint64_t reordered = 0;
  std::uint64_t backwards = 0;       ///< frames time-stamped before the frame preceding them
  std::vector<std::int64_t> rtt_ns;  ///< round trip of every answered read (ns)
};

/// "SECONDS.NANOSECONDS" of an integer-nanosecond time, exactly.
std::string formatTimeNs(std::int64_t t_ns);

class Analyzer {
 public:
  Analyzer(std::ostream& out, Format format, bool per_packet, std::uint16_t port,
           double timeout_us);
  /// One captured frame of pcap link type `linktype` (a DLT_ value as pcap_datalink() gives it:
  /// Ethernet, Linux SLL/SLL2, BSD loopback/null, raw IP and IPv4), captured at `time_ns`
  /// (nanoseconds since the epoch; integers, so that round trips are exact).
  void frame(int linktype, std::int64_t time_ns, const std::uint8_t* data, std::size_t size);
  /// Counts the reads still unanswered as lost and writes the summary.
  void finish();
  const Summary& summary() const { return summary_; }

 private:
  struct Pending {
    std::int64_t time_ns;
    std::uint64_t index;
    bool answered;
  };
  using Key = std::tuple<std::uint32_t, std::uint16_t, std::uint8_t>;  // host ip, port, tl
  struct Line;
  void udp(std::int64_t time_ns, std::uint32_t src_ip, std::uint16_t src_port, std::uint32_t dst_ip,
           std::uint16_t dst_port, const std::uint8_t* payload, std::size_t size);
  void emit(const Line& line);

  std::ostream& out_;
  Format format_;
  bool per_packet_;
  std::uint16_t port_;
  double timeout_us_;
  Summary summary_;
  std::map<Key, Pending> pending_;
  std::map<std::pair<std::uint32_t, std::uint16_t>, Key> last_read_;
  std::uint64_t index_ = 0;
  bool header_written_ = false;
  bool have_time_ = false;
  std::int64_t last_time_ns_ = 0;
};

}  // namespace petmoco::capture
