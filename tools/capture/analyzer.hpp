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
  std::vector<double> rtt_us;    ///< round trip of every answered read
};

class Analyzer {
 public:
  Analyzer(std::ostream& out, Format format, bool per_packet, std::uint16_t port,
           double timeout_us);
  /// One captured frame of pcap link type `linktype`, captured at `time_s` (epoch seconds).
  void frame(int linktype, double time_s, const std::uint8_t* data, std::size_t size);
  /// Counts the reads still unanswered as lost and writes the summary.
  void finish();
  const Summary& summary() const { return summary_; }

 private:
  struct Pending {
    double time_s;
    std::uint64_t index;
    bool answered;
  };
  using Key = std::tuple<std::uint32_t, std::uint16_t, std::uint8_t>;  // host ip, port, tl
  struct Line;
  void udp(double time_s, std::uint32_t src_ip, std::uint16_t src_port, std::uint32_t dst_ip,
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
};

}  // namespace petmoco::capture
