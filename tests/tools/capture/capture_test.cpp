// SPDX-License-Identifier: MIT
// Capture: writes a pcap of a session with known losses, duplicates, malformed and unmatched
// datagrams and round-trip times, then checks what petmoco-capture -r and the Wireshark dissector
// (tshark -X lua_script:...) decode from it.
#include <gtest/gtest.h>
#include <pcap/pcap.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "petmoco/net/client.hpp"
#include "petmoco/net/udp_transport.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/registers.hpp"
#include "support/udp_responder.hpp"

namespace petmoco::net {
namespace {

constexpr std::uint32_t kHostIp = 0x0A000001;   // 10.0.0.1
constexpr std::uint32_t kBoardIp = 0x0A000064;  // 10.0.0.100
constexpr std::uint16_t kHostPort = 40000;

std::string outputDir() { return PETMOCO_TEST_OUTPUT_DIR; }

// Ethernet II + IPv4 (checksum filled) + UDP (checksum 0, allowed for IPv4) around a payload.
std::vector<std::uint8_t> frame(std::uint32_t src_ip, std::uint16_t src_port, std::uint32_t dst_ip,
                                std::uint16_t dst_port, const std::uint8_t* payload,
                                std::size_t size) {
  std::vector<std::uint8_t> f(14 + 20 + 8 + size, 0);
  const std::uint8_t board_mac[6] = {0xFA, 0x61, 0x0E, 0x13, 0x94, 0x00};
  const std::uint8_t host_mac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x01};
  const bool to_board = dst_port == proto::kUdpPort;
  std::copy(to_board ? board_mac : host_mac, (to_board ? board_mac : host_mac) + 6, f.begin());
  std::copy(to_board ? host_mac : board_mac, (to_board ? host_mac : board_mac) + 6, f.begin() + 6);
  f[12] = 0x08;
  std::uint8_t* ip = f.data() + 14;
  ip[0] = 0x45;
  proto::storeBe16(ip + 2, static_cast<std::uint16_t>(20 + 8 + size));
  ip[8] = 64;
  ip[9] = 17;
  proto::storeBe32(ip + 12, src_ip);
  proto::storeBe32(ip + 16, dst_ip);
  std::uint32_t sum = 0;
  for (int i = 0; i < 20; i += 2) sum += proto::loadBe16(ip + i);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  proto::storeBe16(ip + 10, static_cast<std::uint16_t>(~sum));
  std::uint8_t* udp = ip + 20;
  proto::storeBe16(udp, src_port);
  proto::storeBe16(udp + 2, dst_port);
  proto::storeBe16(udp + 4, static_cast<std::uint16_t>(8 + size));
  std::copy(payload, payload + size, udp + 8);
  return f;
}

struct Expected {
  int frames = 0, requests = 0, reads = 0, writes = 0, replies = 0, answered = 0, lost = 0;
  int duplicates = 0, unmatched = 0, malformed = 0, extra_only = 0;
  double rtt_sum = 0, rtt_min = 1e9, rtt_max = 0;
  std::vector<std::string> tshark_lines;  // "tl,tcode,addr" of every well-formed request
};

class PcapWriter {
 public:
  /// `linktype` DLT_EN10MB writes the frames as built; any other drops their Ethernet header
  /// (raw IP, IPv4). `nano`: a nanosecond-precision file.
  explicit PcapWriter(const std::string& path, int linktype = DLT_EN10MB, bool nano = false)
      : linktype_(linktype) {
    dead_ = pcap_open_dead_with_tstamp_precision(
        linktype, 65535, nano ? PCAP_TSTAMP_PRECISION_NANO : PCAP_TSTAMP_PRECISION_MICRO);
    dumper_ = pcap_dump_open(dead_, path.c_str());
  }
  /// One frame at `t_ns` after the session start (nanosecond file: exact).
  void writeNs(long long t_ns, const std::vector<std::uint8_t>& f) {
    pcap_pkthdr h{};
    h.ts.tv_sec = static_cast<time_t>(1700000000 + t_ns / 1000000000);
    h.ts.tv_usec = static_cast<suseconds_t>(t_ns % 1000000000);
    const std::size_t skip = linktype_ == DLT_EN10MB ? 0 : 14;
    h.caplen = static_cast<bpf_u_int32>(f.size() - skip);
    h.len = h.caplen;
    pcap_dump(reinterpret_cast<unsigned char*>(dumper_), &h, f.data() + skip);
  }
  ~PcapWriter() {
    if (dumper_ != nullptr) pcap_dump_close(dumper_);
    pcap_close(dead_);
  }
  bool ok() const { return dumper_ != nullptr; }
  void write(double t_us, const std::vector<std::uint8_t>& f) {
    pcap_pkthdr h{};
    const long long us = static_cast<long long>(t_us + 0.5);
    h.ts.tv_sec = static_cast<time_t>(1700000000 + us / 1000000);
    h.ts.tv_usec = static_cast<suseconds_t>(us % 1000000);
    const std::size_t skip = linktype_ == DLT_EN10MB ? 0 : 14;
    h.caplen = static_cast<bpf_u_int32>(f.size() - skip);
    h.len = h.caplen;
    pcap_dump(reinterpret_cast<unsigned char*>(dumper_), &h, f.data() + skip);
  }

 private:
  int linktype_;
  pcap_t* dead_ = nullptr;
  pcap_dumper_t* dumper_ = nullptr;
};

// The session: 100 quadlet reads (every 20th unanswered, three answered twice, one answered with
// extra data only), 6 block reads of the 60-quadlet block, 10 quadlet writes, a block write, one
// malformed request, one malformed reply, one reply nobody asked for and a DNS packet the filter
// drops.
Expected writeSession(const std::string& path, int linktype = DLT_EN10MB) {
  Expected e;
  PcapWriter w(path, linktype);
  EXPECT_TRUE(w.ok());
  std::uint8_t buf[proto::kMaxDatagramSize];
  std::uint8_t tl = 0;
  double t = 0;
  auto request = [&](const proto::EncodeResult& r) {
    w.write(t, frame(kHostIp, kHostPort, kBoardIp, proto::kUdpPort, buf, r.size));
    ++e.frames;
    ++e.requests;
  };
  auto reply = [&](double at, const proto::EncodeResult& r) {
    w.write(at, frame(kBoardIp, proto::kUdpPort, kHostIp, kHostPort, buf, r.size));
    ++e.frames;
    ++e.replies;
  };
  auto rtt = [&](double us) {
    ++e.answered;
    e.rtt_sum += us;
    e.rtt_min = std::min(e.rtt_min, us);
    e.rtt_max = std::max(e.rtt_max, us);
  };
  proto::ExtraData extra;
  for (int i = 0; i < 100; ++i) {
    tl = static_cast<std::uint8_t>((tl + 1) & 0x3F);
    proto::RequestHeader h;
    h.tl = tl;
    h.address = static_cast<std::uint64_t>(i % 16);
    request(proto::encodeQuadRead(buf, sizeof(buf), h));
    ++e.reads;
    char line[64];
    std::snprintf(line, sizeof line, "%u,4,0x%016llx", tl,
                  static_cast<unsigned long long>(h.address));
    e.tshark_lines.push_back(line);
    proto::ReplyHeader rh;
    rh.tl = tl;
    const double rtt_us = 30.0 + 10.0 * (i % 5);
    if (i % 20 == 19) {
      ++e.lost;
    } else if (i == 42) {
      reply(t + rtt_us, proto::encodeExtraOnlyResponse(buf, sizeof(buf), extra));
      ++e.extra_only;
    } else {
      reply(t + rtt_us, proto::encodeQuadResponse(buf, sizeof(buf), rh,
                                                  0x1000u + static_cast<std::uint32_t>(i), extra));
      rtt(rtt_us);
      if (i == 10 || i == 30 || i == 50) {
        reply(t + rtt_us + 100,
              proto::encodeQuadResponse(buf, sizeof(buf), rh,
                                        0x1000u + static_cast<std::uint32_t>(i), extra));
        ++e.duplicates;
      }
    }
    t += 1000;
  }
  std::uint32_t block[60];
  for (std::size_t k = 0; k < 60; ++k) block[k] = 0xB0000000u + static_cast<std::uint32_t>(k);
  for (int i = 0; i < 6; ++i) {
    tl = static_cast<std::uint8_t>((tl + 1) & 0x3F);
    proto::RequestHeader h;
    h.tl = tl;
    request(proto::encodeBlockRead(buf, sizeof(buf), h, 240));
    ++e.reads;
    char line[64];
    std::snprintf(line, sizeof line, "%u,5,0x%016llx", tl, 0ull);
    e.tshark_lines.push_back(line);
    proto::ReplyHeader rh;
    rh.tl = tl;
    reply(t + 120, proto::encodeBlockResponseQuadlets(buf, sizeof(buf), rh, block, 60, extra));
    rtt(120);
    t += 1000;
  }
  for (int i = 0; i < 10; ++i) {
    tl = static_cast<std::uint8_t>((tl + 1) & 0x3F);
    proto::RequestHeader h;
    h.tl = tl;
    h.address = proto::channelAddress(i % 8 + 1, proto::enc_reg::kLoad);
    request(proto::encodeQuadWrite(buf, sizeof(buf), h, proto::kEncMidRange));
    ++e.writes;
    char line[64];
    std::snprintf(line, sizeof line, "%u,0,0x%016llx", tl,
                  static_cast<unsigned long long>(h.address));
    e.tshark_lines.push_back(line);
    t += 1000;
  }
  {
    tl = static_cast<std::uint8_t>((tl + 1) & 0x3F);
    proto::RequestHeader h;
    h.tl = tl;
    const std::uint32_t dac[9] = {0x80008000, 0x80008001, 0x80008002, 0x80008003, 0x80008004,
                                  0x80008005, 0x80008006, 0x80008007, 0};
    request(proto::encodeBlockWriteQuadlets(buf, sizeof(buf), h, dac, 9));
    ++e.writes;
    char line[64];
    std::snprintf(line, sizeof line, "%u,1,0x%016llx", tl, 0ull);
    e.tshark_lines.push_back(line);
    t += 1000;
  }
  // Malformed request (10 bytes) and malformed reply (5 bytes).
  const std::uint8_t junk[10] = {0, 0, 0xFF, 0xC0, 0, 0x40, 1, 2, 3, 4};
  w.write(t, frame(kHostIp, kHostPort, kBoardIp, proto::kUdpPort, junk, sizeof(junk)));
  w.write(t + 10, frame(kBoardIp, proto::kUdpPort, kHostIp, kHostPort, junk, 5));
  e.frames += 2;
  e.malformed += 2;
  e.tshark_lines.push_back(",,");  // the malformed request: no fields decoded
  // A valid reply to a port that sent nothing.
  proto::ReplyHeader rh;
  rh.tl = 9;
  const auto r = proto::encodeQuadResponse(buf, sizeof(buf), rh, 7, extra);
  w.write(t + 20, frame(kBoardIp, proto::kUdpPort, kHostIp, kHostPort + 1, buf, r.size));
  ++e.frames;
  ++e.replies;
  ++e.unmatched;
  // DNS: not captured by the default filter.
  w.write(t + 30, frame(kHostIp, 5353, kBoardIp, 53, junk, sizeof(junk)));
  return e;
}

std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char b[4096];
  std::size_t n;
  while ((n = fread(b, 1, sizeof b, p)) > 0) out.append(b, n);
  const int rc = pclose(p);
  if (status != nullptr) *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

// Value of "key":number in a JSON line (enough for our own flat summary object).
double jsonNumber(const std::string& line, const std::string& key) {
  const auto at = line.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}

TEST(Capture, SummaryOfAWrittenSessionMatchesWhatWasWritten) {
  const std::string path = outputDir() + "/capture_session.pcap";
  const Expected e = writeSession(path);
  int status = -1;
  const std::string out =
      run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + path + " --format jsonl", &status);
  ASSERT_EQ(status, 0) << out;
  const auto at = out.find("{\"type\":\"summary\"");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string s = out.substr(at);
  EXPECT_EQ(jsonNumber(s, "frames"), e.frames);
  EXPECT_EQ(jsonNumber(s, "requests"), e.requests);
  EXPECT_EQ(jsonNumber(s, "reads"), e.reads);
  EXPECT_EQ(jsonNumber(s, "writes"), e.writes);
  EXPECT_EQ(jsonNumber(s, "replies"), e.replies);
  EXPECT_EQ(jsonNumber(s, "answered"), e.answered);
  EXPECT_EQ(jsonNumber(s, "lost"), e.lost);
  EXPECT_EQ(jsonNumber(s, "duplicates"), e.duplicates);
  EXPECT_EQ(jsonNumber(s, "unmatched"), e.unmatched);
  EXPECT_EQ(jsonNumber(s, "malformed"), e.malformed);
  EXPECT_EQ(jsonNumber(s, "extra_only"), e.extra_only);
  EXPECT_EQ(jsonNumber(s, "late"), 0);
  EXPECT_NEAR(jsonNumber(s, "rtt_min_us"), e.rtt_min, 1.01);
  EXPECT_NEAR(jsonNumber(s, "rtt_max_us"), e.rtt_max, 1.01);
  EXPECT_NEAR(jsonNumber(s, "rtt_mean_us"), e.rtt_sum / e.answered, 1.01);
  EXPECT_NEAR(jsonNumber(s, "loss_percent"), 100.0 * e.lost / e.reads, 0.01);
  // Per-packet lines: one JSON object per captured frame before the summary.
  int lines = 0;
  std::istringstream is(out.substr(0, at));
  for (std::string l; std::getline(is, l);) lines += l.rfind("{\"type\":\"packet\"", 0) == 0;
  EXPECT_EQ(lines, e.frames);
}

TEST(Capture, TextLinesShowTheDecodedFields) {
  const std::string path = outputDir() + "/capture_text.pcap";
  writeSession(path);
  int status = -1;
  const std::string out = run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + path, &status);
  ASSERT_EQ(status, 0);
  EXPECT_NE(out.find("req 10.0.0.1:40000 > 10.0.0.100:1394 QREAD node=0 tl=1 addr=0x0 gen=0"),
            std::string::npos)
      << out.substr(0, 400);
  EXPECT_NE(
      out.find("QRESPONSE node=0 tl=1 data=0x00001000 gen=0 flags=0x00 status=ok rtt_us=30.0"),
      std::string::npos);
  EXPECT_NE(out.find("BRESPONSE node=0 tl=37 len=240 data=0xb0000000"), std::string::npos);
  EXPECT_NE(out.find("status=dup"), std::string::npos);
  EXPECT_NE(out.find("MALFORMED size=10 error=\"too short\""), std::string::npos);
  EXPECT_NE(out.find("# summary frames="), std::string::npos);
}

TEST(Capture, CsvHasAHeaderAndOneRowPerFrame) {
  const std::string path = outputDir() + "/capture_csv.pcap";
  const Expected e = writeSession(path);
  const std::string out = run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + path + " --format csv");
  std::istringstream is(out);
  std::string header;
  std::getline(is, header);
  EXPECT_EQ(header.rfind("index,time_s,dir,src,dst,size,kind", 0), 0u);
  int rows = 0;
  for (std::string l; std::getline(is, l);) rows += !l.empty() && l[0] != '#';
  EXPECT_EQ(rows, e.frames);
}

TEST(Capture, UsageErrorsExitTwoAndMissingFilesExitOne) {
  int status = -1;
  run(std::string(PETMOCO_CAPTURE_EXE) + " 2>/dev/null", &status);
  EXPECT_EQ(status, 2);
  run(std::string(PETMOCO_CAPTURE_EXE) + " -r x -i lo 2>/dev/null", &status);
  EXPECT_EQ(status, 2);
  run(std::string(PETMOCO_CAPTURE_EXE) + " -r /nonexistent.pcap 2>/dev/null", &status);
  EXPECT_EQ(status, 1);
  const std::string v = run(std::string(PETMOCO_CAPTURE_EXE) + " --version", &status);
  EXPECT_EQ(status, 0);
  EXPECT_FALSE(v.empty());
}

TEST(Capture, WriteOptionSavesTheFramesItRead) {
  const std::string path = outputDir() + "/capture_in.pcap";
  const std::string copy = outputDir() + "/capture_copy.pcap";
  const Expected e = writeSession(path);
  int status = -1;
  run(std::string(PETMOCO_CAPTURE_EXE) + " -q -r " + path + " -w " + copy, &status);
  ASSERT_EQ(status, 0);
  const std::string out =
      run(std::string(PETMOCO_CAPTURE_EXE) + " -q -r " + copy + " --format jsonl");
  EXPECT_EQ(jsonNumber(out, "frames"), e.frames);
  EXPECT_EQ(jsonNumber(out, "lost"), e.lost);
}

// Raw-IP and IPv4 (link type 228) captures, which have no Ethernet header, decode like Ethernet.
TEST(Capture, ReadsRawIpAndIpv4LinkTypes) {
  for (const int linktype : {DLT_RAW, 228 /* DLT_IPV4 */}) {
    const std::string path = outputDir() + "/capture_link" + std::to_string(linktype) + ".pcap";
    const Expected e = writeSession(path, linktype);
    int status = -1;
    const std::string out =
        run(std::string(PETMOCO_CAPTURE_EXE) + " -q -r " + path + " --format jsonl", &status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(jsonNumber(out, "requests"), e.requests) << linktype << ": " << out;
    EXPECT_EQ(jsonNumber(out, "answered"), e.answered) << linktype;
    EXPECT_EQ(jsonNumber(out, "malformed"), e.malformed) << linktype;
    EXPECT_EQ(jsonNumber(out, "not_protocol"), 0) << linktype;
  }
}

// A reply time-stamped before its request is capture reordering: counted, never a negative RTT.
TEST(Capture, BackwardsTimestampsAreReportedAsReorderingNotRoundTrips) {
  const std::string path = outputDir() + "/capture_backwards.pcap";
  {
    PcapWriter w(path);
    std::uint8_t buf[proto::kMaxDatagramSize];
    for (int i = 0; i < 3; ++i) {
      const auto tl = static_cast<std::uint8_t>(i + 1);
      proto::RequestHeader h;
      h.tl = tl;
      const proto::EncodeResult q = proto::encodeQuadRead(buf, sizeof buf, h);
      const double t = 1000.0 * (i + 1);
      w.write(t, frame(kHostIp, kHostPort, kBoardIp, proto::kUdpPort, buf, q.size));
      proto::Request req;
      ASSERT_EQ(proto::decodeRequest(buf, q.size, req), proto::CodecError::kOk);
      const proto::EncodeResult r = proto::encodeQuadResponse(
          buf, sizeof buf, proto::replyHeaderFor(req, 0), 0x1234, {}, proto::CrcFill::kZero);
      // The second reply is stamped 200 us before its request.
      w.write(i == 1 ? t - 200.0 : t + 50.0,
              frame(kBoardIp, proto::kUdpPort, kHostIp, kHostPort, buf, r.size));
    }
  }
  int status = -1;
  const std::string out =
      run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + path + " --format jsonl", &status);
  ASSERT_EQ(status, 0) << out;
  const std::string s = out.substr(out.find("{\"type\":\"summary\""));
  EXPECT_EQ(jsonNumber(s, "reordered"), 1) << s;
  EXPECT_EQ(jsonNumber(s, "backwards"), 1) << s;
  EXPECT_EQ(jsonNumber(s, "answered"), 2) << s;
  EXPECT_EQ(jsonNumber(s, "lost"), 0) << s;
  EXPECT_NEAR(jsonNumber(s, "rtt_min_us"), 50.0, 1e-9) << s;
  EXPECT_NE(out.find("\"status\":\"reordered\""), std::string::npos) << out;
}

// Time stamps are integer nanoseconds end to end: a nanosecond pcap gives exact round trips and
// times (a double in seconds holds only about 0.2 us at today's epoch).
TEST(Capture, KeepsNanosecondTimestampsExactly) {
  const std::string path = outputDir() + "/capture_nano.pcap";
  {
    PcapWriter w(path, DLT_EN10MB, true);
    std::uint8_t buf[proto::kMaxDatagramSize];
    proto::RequestHeader h;
    h.tl = 5;
    const proto::EncodeResult q = proto::encodeQuadRead(buf, sizeof buf, h);
    w.writeNs(1, frame(kHostIp, kHostPort, kBoardIp, proto::kUdpPort, buf, q.size));
    proto::Request req;
    ASSERT_EQ(proto::decodeRequest(buf, q.size, req), proto::CodecError::kOk);
    const proto::EncodeResult r = proto::encodeQuadResponse(
        buf, sizeof buf, proto::replyHeaderFor(req, 0), 7, {}, proto::CrcFill::kZero);
    w.writeNs(1 + 1234, frame(kBoardIp, proto::kUdpPort, kHostIp, kHostPort, buf, r.size));
  }
  int status = -1;
  const std::string out = run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + path, &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find(" 1700000000.000000001 req "), std::string::npos) << out;
  EXPECT_NE(out.find(" 1700000000.000001235 rsp "), std::string::npos) << out;
  EXPECT_NE(out.find("rtt_us=1.234 "), std::string::npos) << out;
}

// Every write is checked: -o, -w and standard output on a full device exit 1 with a message.
TEST(Capture, WriteErrorsExitOne) {
  if (!std::ofstream("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string path = outputDir() + "/capture_full.pcap";
  writeSession(path);
  const std::string exe = PETMOCO_CAPTURE_EXE;
  int status = -1;
  std::string err = run(exe + " -r " + path + " -o /dev/full 2>&1", &status);
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("/dev/full"), std::string::npos) << err;
  err = run(exe + " -q -r " + path + " -w /dev/full 2>&1 >/dev/null", &status);
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("/dev/full"), std::string::npos) << err;
  err = run(exe + " -r " + path + " 2>&1 >/dev/full", &status);
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("standard output"), std::string::npos) << err;
  // Reading a file and writing it back onto itself is refused.
  const std::string self = outputDir() + "/capture_self.pcap";
  writeSession(self);
  run(exe + " -q -r " + self + " -w " + self + " 2>/dev/null", &status);
  EXPECT_EQ(status, 2);
  run(exe + " -q -r " + self + " >/dev/null", &status);
  EXPECT_EQ(status, 0) << "the refused run must leave the input intact";
}

TEST(Dissector, TsharkDecodesTheFieldsOfEveryRequest) {
  const std::string tshark = PETMOCO_TSHARK;
  if (tshark.empty() || tshark.find("NOTFOUND") != std::string::npos) {
    GTEST_SKIP() << "tshark is not installed (Debian package 'tshark'): the Wireshark dissector "
                    "test is skipped";
  }
  const std::string path = outputDir() + "/capture_dissector.pcap";
  const Expected e = writeSession(path);
  const std::string base = tshark + " -X lua_script:" + PETMOCO_DISSECTOR + " -r " + path;
  int status = -1;
  const std::string requests = run(
      base +
          " -Y 'dvrk.request' -T fields -E separator=, -e dvrk.tl -e dvrk.tcode -e dvrk.addr 2>&1",
      &status);
  ASSERT_EQ(status, 0) << requests;
  std::istringstream is(requests);
  std::vector<std::string> got;
  for (std::string l; std::getline(is, l);) {
    if (!l.empty() && l.rfind("Running as user", 0) != 0) got.push_back(l);
  }
  EXPECT_EQ(got, e.tshark_lines);
  // Replies: quadlet data, block length, extra-data generation and the malformed ones.
  const std::string replies =
      run(base +
          " -Y 'dvrk.reply' -T fields -E separator=, -e dvrk.tl -e dvrk.tcode "
          "-e dvrk.qdata -e dvrk.length -e dvrk.extra.gen 2>&1");
  EXPECT_NE(replies.find("1,6,0x00001000,,0"), std::string::npos) << replies.substr(0, 300);
  EXPECT_NE(replies.find(",7,,240,0"), std::string::npos);
  const std::string malformed = run(base + " -Y 'dvrk.malformed' -T fields -e frame.number 2>&1");
  int n = 0;
  std::istringstream ms(malformed);
  for (std::string l; std::getline(ms, l);) n += !l.empty() && l.rfind("Running as user", 0) != 0;
  EXPECT_EQ(n, e.malformed);
}

TEST(Capture, LiveOnLoopbackPairsARealUdpSession) {
  test::UdpResponder responder(INADDR_LOOPBACK);
  const std::string port = std::to_string(responder.port());
  const std::string pcap = outputDir() + "/capture_live.pcap";
  // 30 reads (60 frames) and 5 writes; the capture stops after 65 frames or 10 s.
  const std::string command = std::string(PETMOCO_CAPTURE_EXE) + " -i lo --port " + port +
                              " -c 65 -d 4 -q --format jsonl -w " + pcap + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  // Wait until the capture is active (the tool says so on stderr) before making traffic.
  std::string out;
  char line[512];
  bool listening = false;
  while (!listening && std::fgets(line, sizeof line, p) != nullptr) {
    out += line;
    listening = std::string(line).find("listening on lo") != std::string::npos;
  }
  UdpConfig config;
  config.server_ip = "127.0.0.1";
  config.server_port = responder.port();
  config.local_ip = "127.0.0.1";
  UdpTransport transport(config);
  Client client(transport);
  client.setTimeout(std::chrono::microseconds(200000));
  int ok = 0;
  for (int i = 0; i < 30; ++i) {
    std::uint32_t v;
    ok += client.readQuadlet(0, static_cast<std::uint64_t>(i), v) == Status::kOk;
    if (i % 6 == 0) client.writeQuadlet(0, 6, static_cast<std::uint32_t>(i));
  }
  char b[4096];
  std::size_t n;
  while ((n = fread(b, 1, sizeof b, p)) > 0) out.append(b, n);
  const int rc = pclose(p);
  const int status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (status == 1 && out.find("cannot capture") != std::string::npos) {
    GTEST_SKIP() << "live capture on lo is not permitted here: " << out;
  }
  ASSERT_EQ(status, 0) << out;
  ASSERT_TRUE(listening) << out;
  ASSERT_EQ(ok, 30);
  EXPECT_EQ(jsonNumber(out, "frames"), 65) << out;
  EXPECT_EQ(jsonNumber(out, "reads"), 30);
  EXPECT_EQ(jsonNumber(out, "writes"), 5);
  EXPECT_EQ(jsonNumber(out, "answered"), 30);
  EXPECT_EQ(jsonNumber(out, "lost"), 0);
  EXPECT_GT(jsonNumber(out, "rtt_mean_us"), 0.0);
  // The saved file reads back with the same figures.
  const std::string again = run(std::string(PETMOCO_CAPTURE_EXE) + " -r " + pcap + " --port " +
                                port + " -q --format jsonl");
  EXPECT_EQ(jsonNumber(again, "answered"), 30);
}

}  // namespace
}  // namespace petmoco::net
