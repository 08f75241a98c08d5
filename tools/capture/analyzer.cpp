// SPDX-License-Identifier: MIT
// petmoco-capture's analysis (see analyzer.hpp). Decoding is the library codec, petmoco::proto.
#include "analyzer.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <numeric>

#include "petmoco/proto/bytes.hpp"
#include "petmoco/proto/packet.hpp"

namespace petmoco::capture {

namespace {

// pcap link types (values from the tcpdump.org LINKTYPE list).
constexpr int kLinkNull = 0;
constexpr int kLinkEthernet = 1;
constexpr int kLinkRaw = 101;
constexpr int kLinkRawOld1 = 12;
constexpr int kLinkRawOld2 = 14;
constexpr int kLinkLinuxSll = 113;
constexpr int kLinkLinuxSll2 = 276;
constexpr int kLinkLoop = 108;
constexpr int kLinkIpv4 = 228;  // LINKTYPE_IPV4 / DLT_IPV4: raw IPv4, no link header

std::string endpoint(std::uint32_t ip, std::uint16_t port) {
  char b[32];
  std::snprintf(b, sizeof b, "%u.%u.%u.%u:%u", ip >> 24, (ip >> 16) & 0xFF, (ip >> 8) & 0xFF,
                ip & 0xFF, port);
  return b;
}

std::string hex(std::uint64_t v, int width = 0) {
  char b[32];
  std::snprintf(b, sizeof b, "0x%0*" PRIx64, width, v);
  return b;
}

std::string number(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string jsonEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += c;
  }
  return r;
}

}  // namespace

std::string formatTimeNs(std::int64_t t_ns) {
  const bool negative = t_ns < 0;
  // Magnitude as unsigned: -INT64_MIN does not fit an int64.
  const std::uint64_t m =
      negative ? 0 - static_cast<std::uint64_t>(t_ns) : static_cast<std::uint64_t>(t_ns);
  char b[48];
  std::snprintf(b, sizeof b, "%s%" PRIu64 ".%09" PRIu64, negative ? "-" : "", m / 1000000000u,
                m % 1000000000u);
  return b;
}

struct Analyzer::Line {
  std::uint64_t index = 0;
  std::int64_t time_ns = 0;
  std::string dir;
  std::string src;
  std::string dst;
  std::size_t size = 0;
  std::string kind;
  std::string node;
  std::string tl;
  std::string addr;
  std::string length;
  std::string data;
  std::string gen;
  std::string flags;
  std::string status;
  std::string rtt_us;
  std::string error;
};

Analyzer::Analyzer(std::ostream& out, Format format, bool per_packet, std::uint16_t port,
                   double timeout_us)
    : out_(out), format_(format), per_packet_(per_packet), port_(port), timeout_us_(timeout_us) {}

void Analyzer::frame(int linktype, std::int64_t time_ns, const std::uint8_t* data,
                     std::size_t size) {
  ++summary_.frames;
  if (have_time_ && time_ns < last_time_ns_) ++summary_.backwards;
  have_time_ = true;
  last_time_ns_ = time_ns;
  std::size_t off = 0;
  std::uint16_t ethertype = 0;
  switch (linktype) {
    case kLinkEthernet:
      if (size < 14) break;
      ethertype = proto::loadBe16(data + 12);
      off = 14;
      if (ethertype == 0x8100 && size >= 18) {  // one 802.1Q tag
        ethertype = proto::loadBe16(data + 16);
        off = 18;
      }
      break;
    case kLinkLinuxSll:
      if (size < 16) break;
      ethertype = proto::loadBe16(data + 14);
      off = 16;
      break;
    case kLinkLinuxSll2:
      if (size < 20) break;
      ethertype = proto::loadBe16(data);
      off = 20;
      break;
    case kLinkRaw:
    case kLinkRawOld1:
    case kLinkRawOld2:
    case kLinkIpv4:
      ethertype = 0x0800;  // the version nibble is checked below (raw IP may carry IPv6)
      break;
    case kLinkNull:
    case kLinkLoop:
      if (size < 4) break;
      // Address family 2 (AF_INET), in either byte order.
      if (data[0] == 2 || data[3] == 2) ethertype = 0x0800;
      off = 4;
      break;
    default:
      break;
  }
  if (ethertype != 0x0800 || size < off + 20) {
    ++summary_.not_protocol;
    return;
  }
  const std::uint8_t* ip = data + off;
  const std::size_t ip_avail = size - off;
  const unsigned ihl = 4u * (ip[0] & 0x0Fu);
  if ((ip[0] >> 4) != 4 || ihl < 20 || ip_avail < ihl + 8 || ip[9] != 17) {
    ++summary_.not_protocol;
    return;
  }
  const std::uint16_t frag = proto::loadBe16(ip + 6);
  const std::size_t total = std::min<std::size_t>(proto::loadBe16(ip + 2), ip_avail);
  const std::uint32_t src_ip = proto::loadBe32(ip + 12);
  const std::uint32_t dst_ip = proto::loadBe32(ip + 16);
  const std::uint8_t* udp_hdr = ip + ihl;
  const std::uint16_t src_port = proto::loadBe16(udp_hdr);
  const std::uint16_t dst_port = proto::loadBe16(udp_hdr + 2);
  if ((frag & 0x3FFF) != 0) {
    ++summary_.fragments;
    return;
  }
  if (src_port != port_ && dst_port != port_) {
    ++summary_.not_protocol;
    return;
  }
  const std::size_t udp_len = proto::loadBe16(udp_hdr + 4);
  if (total < ihl + 8) {
    ++summary_.not_protocol;
    return;
  }
  std::size_t payload = std::min(udp_len >= 8 ? udp_len - 8 : 0, total - ihl - 8);
  udp(time_ns, src_ip, src_port, dst_ip, dst_port, udp_hdr + 8, payload);
}

void Analyzer::udp(std::int64_t time_ns, std::uint32_t src_ip, std::uint16_t src_port,
                   std::uint32_t dst_ip, std::uint16_t dst_port, const std::uint8_t* payload,
                   std::size_t size) {
  Line line;
  line.index = ++index_;
  line.time_ns = time_ns;
  line.src = endpoint(src_ip, src_port);
  line.dst = endpoint(dst_ip, dst_port);
  line.size = size;
  if (dst_port == port_) {
    line.dir = "req";
    proto::Request req;
    const proto::CodecError e = proto::decodeRequest(payload, size, req);
    if (e != proto::CodecError::kOk) {
      ++summary_.malformed;
      line.kind = "MALFORMED";
      line.error = proto::errorName(e);
      emit(line);
      return;
    }
    ++summary_.requests;
    line.kind = proto::tcodeName(req.tcode);
    line.node = std::to_string(req.header.node);
    line.tl = std::to_string(req.header.tl);
    line.addr = hex(req.header.address);
    line.gen = std::to_string(req.header.bus_generation);
    line.flags = hex(req.header.fw_flags, 2);
    if (req.tcode == proto::Tcode::kQuadWrite) line.data = hex(req.quadlet, 8);
    if (req.tcode == proto::Tcode::kBlockRead || req.tcode == proto::Tcode::kBlockWrite) {
      line.length = std::to_string(req.length);
    }
    if (req.tcode == proto::Tcode::kBlockWrite) line.data = hex(proto::loadBe32(req.data), 8);
    if (!req.header_crc_ok) line.error = "header CRC differs";
    const bool is_read =
        req.tcode == proto::Tcode::kQuadRead || req.tcode == proto::Tcode::kBlockRead;
    if (is_read) {
      ++summary_.reads;
      const Key key{src_ip, src_port, req.header.tl};
      auto it = pending_.find(key);
      if (it != pending_.end() && !it->second.answered) ++summary_.lost;  // label reused
      pending_[key] = Pending{time_ns, line.index, false};
      last_read_[{src_ip, src_port}] = key;
    } else {
      ++summary_.writes;
    }
    emit(line);
    return;
  }
  line.dir = "rsp";
  proto::Reply reply;
  const proto::CodecError e = proto::decodeReply(payload, size, reply);
  if (e != proto::CodecError::kOk) {
    ++summary_.malformed;
    line.kind = "MALFORMED";
    line.error = proto::errorName(e);
    emit(line);
    return;
  }
  ++summary_.replies;
  line.gen = std::to_string(reply.extra.bus_generation);
  line.flags = hex(reply.extra.flags, 2);
  Pending* pending = nullptr;
  if (reply.kind == proto::ReplyKind::kExtraOnly) {
    ++summary_.extra_only;
    line.kind = "EXTRA_ONLY";
    auto last = last_read_.find({dst_ip, dst_port});
    if (last != last_read_.end()) {
      auto it = pending_.find(last->second);
      if (it != pending_.end() && !it->second.answered) {
        it->second.answered = true;  // the board said it dropped it: not lost, not answered
      }
    }
    line.status = "dropped";
    emit(line);
    return;
  }
  line.kind = proto::tcodeName(reply.tcode);
  line.node = std::to_string(reply.header.source_node);
  line.tl = std::to_string(reply.header.tl);
  if (reply.kind == proto::ReplyKind::kQuadlet) {
    line.data = hex(reply.quadlet, 8);
  } else {
    line.length = std::to_string(reply.length);
    line.data = hex(proto::loadBe32(reply.data), 8);
  }
  const Key key{dst_ip, dst_port, reply.header.tl};
  auto it = pending_.find(key);
  if (it != pending_.end()) pending = &it->second;
  if (pending == nullptr) {
    ++summary_.unmatched;
    line.status = "unmatched";
  } else if (pending->answered) {
    ++summary_.duplicates;
    line.status = "dup";
  } else if (time_ns < pending->time_ns) {
    // Time-stamped before its request: the capture reordered them; no round trip to report.
    pending->answered = true;
    ++summary_.reordered;
    line.status = "reordered";
  } else {
    pending->answered = true;
    ++summary_.answered;
    const std::int64_t rtt_ns = time_ns - pending->time_ns;
    summary_.rtt_ns.push_back(rtt_ns);
    const double rtt = static_cast<double>(rtt_ns) * 1e-3;
    line.rtt_us = number(rtt, 3);
    if (rtt > timeout_us_) {
      ++summary_.late;
      line.status = "late";
    } else {
      line.status = "ok";
    }
  }
  emit(line);
}

void Analyzer::emit(const Line& l) {
  if (!per_packet_) return;
  const std::string t = formatTimeNs(l.time_ns);
  switch (format_) {
    case Format::kText: {
      std::string s = "#" + std::to_string(l.index) + " " + t + " " + l.dir + " " + l.src + " > " +
                      l.dst + " " + l.kind;
      auto field = [&s](const char* name, const std::string& v) {
        if (!v.empty()) s += std::string(" ") + name + "=" + v;
      };
      field("node", l.node);
      field("tl", l.tl);
      field("addr", l.addr);
      field("len", l.length);
      field("data", l.data);
      field("gen", l.gen);
      field("flags", l.flags);
      field("status", l.status);
      field("rtt_us", l.rtt_us);
      field("size", std::to_string(l.size));
      if (!l.error.empty()) s += " error=\"" + l.error + "\"";
      out_ << s << '\n';
      break;
    }
    case Format::kCsv:
      if (!header_written_) {
        out_ << "index,time_s,dir,src,dst,size,kind,node,tl,addr,length,data,gen,flags,status,"
                "rtt_us,error\n";
        header_written_ = true;
      }
      out_ << l.index << ',' << t << ',' << l.dir << ',' << l.src << ',' << l.dst << ',' << l.size
           << ',' << l.kind << ',' << l.node << ',' << l.tl << ',' << l.addr << ',' << l.length
           << ',' << l.data << ',' << l.gen << ',' << l.flags << ',' << l.status << ',' << l.rtt_us
           << ',' << l.error << '\n';
      break;
    case Format::kJsonl: {
      std::string s = "{\"type\":\"packet\",\"index\":" + std::to_string(l.index) +
                      ",\"time_s\":" + t + ",\"dir\":\"" + l.dir + "\",\"src\":\"" + l.src +
                      "\",\"dst\":\"" + l.dst + "\",\"size\":" + std::to_string(l.size) +
                      ",\"kind\":\"" + l.kind + "\"";
      auto num = [&s](const char* name, const std::string& v) {
        if (!v.empty()) s += std::string(",\"") + name + "\":" + v;
      };
      auto str = [&s](const char* name, const std::string& v) {
        if (!v.empty()) s += std::string(",\"") + name + "\":\"" + jsonEscape(v) + "\"";
      };
      num("node", l.node);
      num("tl", l.tl);
      str("addr", l.addr);
      num("length", l.length);
      str("data", l.data);
      num("gen", l.gen);
      str("flags", l.flags);
      str("status", l.status);
      num("rtt_us", l.rtt_us);
      str("error", l.error);
      out_ << s << "}\n";
      break;
    }
  }
}

void Analyzer::finish() {
  for (const auto& [key, p] : pending_) {
    if (!p.answered) ++summary_.lost;
  }
  pending_.clear();
  const Summary& s = summary_;
  std::vector<double> rtt;
  rtt.reserve(s.rtt_ns.size());
  for (const std::int64_t ns : s.rtt_ns) rtt.push_back(static_cast<double>(ns) * 1e-3);
  std::sort(rtt.begin(), rtt.end());
  auto pct = [&rtt](double q) {
    if (rtt.empty()) return 0.0;
    const std::size_t i =
        std::min(rtt.size() - 1, static_cast<std::size_t>(q * static_cast<double>(rtt.size())));
    return rtt[i];
  };
  const double mean =
      rtt.empty() ? 0.0
                  : std::accumulate(rtt.begin(), rtt.end(), 0.0) / static_cast<double>(rtt.size());
  const double loss =
      s.reads == 0 ? 0.0 : 100.0 * static_cast<double>(s.lost) / static_cast<double>(s.reads);
  const std::pair<const char*, std::uint64_t> counts[] = {
      {"frames", s.frames},       {"requests", s.requests},         {"reads", s.reads},
      {"writes", s.writes},       {"replies", s.replies},           {"answered", s.answered},
      {"lost", s.lost},           {"duplicates", s.duplicates},     {"unmatched", s.unmatched},
      {"late", s.late},           {"extra_only", s.extra_only},     {"malformed", s.malformed},
      {"fragments", s.fragments}, {"not_protocol", s.not_protocol}, {"reordered", s.reordered},
      {"backwards", s.backwards}};
  const std::pair<const char*, double> times[] = {{"rtt_min_us", rtt.empty() ? 0.0 : rtt.front()},
                                                  {"rtt_mean_us", mean},
                                                  {"rtt_p50_us", pct(0.5)},
                                                  {"rtt_p99_us", pct(0.99)},
                                                  {"rtt_max_us", rtt.empty() ? 0.0 : rtt.back()},
                                                  {"loss_percent", loss}};
  if (format_ == Format::kJsonl) {
    std::string j = "{\"type\":\"summary\"";
    for (const auto& [k, v] : counts) j += std::string(",\"") + k + "\":" + std::to_string(v);
    for (const auto& [k, v] : times) j += std::string(",\"") + k + "\":" + number(v, 3);
    out_ << j << "}\n";
    return;
  }
  out_ << "# summary";
  for (const auto& [k, v] : counts) out_ << ' ' << k << '=' << v;
  out_ << "\n# timing";
  for (const auto& [k, v] : times) out_ << ' ' << k << '=' << number(v, 3);
  out_ << '\n';
}

}  // namespace petmoco::capture
