// SPDX-License-Identifier: MIT
// Writes the seed inputs of the fuzz corpus (tests/fuzz/corpus/<target>/seed_*): one or a few
// valid inputs per target, built with the same writers and codecs the tests use. Run once by
// hand (`petmoco_fuzz_make_seeds tests/fuzz/corpus`); what libFuzzer finds from these seeds is
// added with tools/fuzz.sh --merge. See tests/fuzz/corpus/README.md.
#include <pcap/pcap.h>
#include <sys/stat.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "../host/motion/c3d_writer.hpp"
#include "../host/ur/reference_packets.hpp"
#include "frames.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/motion/trajectory.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/rt_block.hpp"

namespace {

std::string g_root;

void put(const std::string& target, const std::string& name, const std::vector<std::uint8_t>& b) {
  const std::string dir = g_root + "/" + target;
  ::mkdir(dir.c_str(), 0755);
  std::ofstream out(dir + "/seed_" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void putText(const std::string& target, const std::string& name, const std::string& text) {
  put(target, name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

petmoco::test::C3dSpec c3dSpec(petmoco::test::Proc proc, bool float_data) {
  petmoco::test::C3dSpec s;
  s.proc = proc;
  s.float_data = float_data;
  s.scale = 0.125;
  s.rate = 100.0;
  s.labels = {"LFHD", "RFHD", "C7"};
  for (int f = 0; f < 6; ++f) {
    std::vector<std::array<double, 4>> frame;
    for (int m = 0; m < 3; ++m) {
      frame.push_back({100.0 * m + f, 20.0 * m - f, 1500.0 + f, f == 3 && m == 1 ? -1.0 : 2.0});
    }
    s.frames.push_back(frame);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace petmoco;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  g_root = argv[1];
  ::mkdir(g_root.c_str(), 0755);

  using petmoco::test::Proc;
  put("c3d", "intel_float", petmoco::test::buildC3d(c3dSpec(Proc::kIntel, true)));
  put("c3d", "mips_int", petmoco::test::buildC3d(c3dSpec(Proc::kMips, false)));
  put("c3d", "dec_float", petmoco::test::buildC3d(c3dSpec(Proc::kDec, true)));

  putText("trc", "two_markers",
          "PathFileType\t4\t(X/Y/Z)\tseed.trc\n"
          "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\n"
          "60.00\t60.00\t4\t2\tmm\t60.00\n"
          "Frame#\tTime\tA\t\t\tB\t\t\n"
          "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
          "\n"
          "1\t0.000\t1\t2\t3\t4\t5\t6\n"
          "2\t0.017\t1.5\t2\t3\t\t\t\n"
          "3\t0.033\t2\t2\t3\t4\t5\t6\n"
          "4\t0.050\t2.5\t2\t3\t4\t5\t6\n");
  putText("marker_csv", "two_markers",
          "frame,time_s,A_x,A_y,A_z,B_x,B_y,B_z\n"
          "10,0.00000,1,2,3,4,5,6\n"
          "11,0.01667,1,2,3,,,\n"
          "12,0.03333,1,2,3,nan,5,6\n"
          "13,0.05000,1,2,3,4,5,6\n");
  putText("geometry", "proposed", kin::StringPlatform::proposedGeometry().toConfigText());

  motion::Trajectory tr;
  tr.rate_hz = 60.0;
  for (int i = 0; i < 5; ++i) {
    motion::TrajectorySample s;
    s.t = i / 60.0;
    for (std::size_t a = 0; a < 6; ++a) s.pose[a] = 0.5 * i * (static_cast<double>(a) + 1.0);
    tr.samples.push_back(s);
  }
  const std::string tmp = g_root + "/trajectory.tmp";
  motion::writeTrajectoryCsv(tmp, tr, {"seed"});
  put("trajectory", "five_samples", fileBytes(tmp));
  std::remove(tmp.c_str());

  std::array<std::uint8_t, proto::kMaxDatagramSize> buf{};
  proto::RequestHeader h;
  h.node = 0;
  h.tl = 5;
  h.address = 4;
  auto datagram = [&](const proto::EncodeResult& e) {
    return std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(e.size));
  };
  put("dvrk_datagram", "quad_read", datagram(proto::encodeQuadRead(buf.data(), buf.size(), h)));
  put("dvrk_datagram", "quad_write",
      datagram(proto::encodeQuadWrite(buf.data(), buf.size(), h, 0x12345678u)));
  h.address = 0;
  put("dvrk_datagram", "block_read",
      datagram(proto::encodeBlockRead(buf.data(), buf.size(), h, 240)));
  proto::Request req;
  proto::decodeRequest(buf.data(), proto::encodeQuadRead(buf.data(), buf.size(), h).size, req);
  const proto::ReplyHeader rh = proto::replyHeaderFor(req, 0);
  put("dvrk_datagram", "quad_response",
      datagram(proto::encodeQuadResponse(buf.data(), buf.size(), rh, 0x44514C41u, {},
                                         proto::CrcFill::kZero)));
  std::array<std::uint32_t, 60> block{};
  for (std::size_t i = 0; i < block.size(); ++i)
    block[i] = 0x800000u + static_cast<std::uint32_t>(i);
  put("dvrk_datagram", "block_response",
      datagram(proto::encodeBlockResponseQuadlets(buf.data(), buf.size(), rh, block.data(), 60, {},
                                                  proto::CrcFill::kZero)));
  put("dvrk_datagram", "extra_only",
      datagram(proto::encodeExtraOnlyResponse(buf.data(), buf.size(), {})));

  for (const std::uint32_t size : {812u, 1044u, 1060u, 1108u, 1116u, 1140u, 1220u}) {
    std::vector<std::uint8_t> stream = {97};  // read in chunks of 98 bytes
    for (int k = 0; k < 3; ++k) {
      const auto p = petmoco::test::build(size, 1.0 + 0.008 * k);
      stream.insert(stream.end(), p.begin(), p.end());
    }
    put("ur_packet", "stream_" + std::to_string(size), stream);
  }

  const char* lines[] = {"speedl([0.05,0,0,0,0,0],0.5,0.1)",
                         "stopl(1.0)",
                         "speedj([0.1,0,0,0,0,0],1.0,0.2)",
                         "stopj(2.0)",
                         "movej([0,-1.57,1.57,-1.57,-1.57,0],a=1.4,v=1.05)",
                         "power on",
                         "robotmode",
                         "unlock protective stop"};
  for (std::size_t i = 0; i < sizeof lines / sizeof lines[0]; ++i) {
    putText("urscript", "line_" + std::to_string(i), lines[i]);
  }

  // capture: link type byte (1 = Ethernet), then length-prefixed frames: a read and its reply.
  const auto frameOf = [&](const proto::EncodeResult& e, bool to_board) {
    const petmoco::test::Bytes payload(buf.begin(), buf.begin() + static_cast<long>(e.size));
    if (to_board)
      return petmoco::test::udpFrame(payload, petmoco::test::boardMacOf(0), petmoco::test::kBoardIp,
                                     1394);
    return petmoco::test::pad60(petmoco::test::ethernet(
        petmoco::test::kHostMac, petmoco::test::boardMacOf(0), 0x0800,
        petmoco::test::ipv4(petmoco::test::kBoardIp, petmoco::test::kHostIp, 17,
                            petmoco::test::udp(petmoco::test::kBoardIp, petmoco::test::kHostIp,
                                               1394, petmoco::test::kHostPort, payload, false))));
  };
  std::vector<std::uint8_t> capture = {1};
  for (const petmoco::test::Bytes& f :
       {frameOf(proto::encodeQuadRead(buf.data(), buf.size(), h), true),
        frameOf(proto::encodeQuadResponse(buf.data(), buf.size(), rh, 7, {}, proto::CrcFill::kZero),
                false)}) {
    capture.push_back(static_cast<std::uint8_t>(f.size() >> 8));
    capture.push_back(static_cast<std::uint8_t>(f.size()));
    capture.insert(capture.end(), f.begin(), f.end());
  }
  put("capture", "read_reply", capture);

  // pcap: the same two frames in a nanosecond pcap file.
  pcap_t* dead =
      pcap_open_dead_with_tstamp_precision(DLT_EN10MB, 65535, PCAP_TSTAMP_PRECISION_NANO);
  const std::string pcap_tmp = g_root + "/pcap.tmp";
  pcap_dumper_t* dumper = pcap_dump_open(dead, pcap_tmp.c_str());
  std::size_t at = 1;
  for (long long t_ns = 1000; at + 2 <= capture.size(); t_ns += 30000) {
    const std::size_t n = (capture[at] << 8) | capture[at + 1];
    pcap_pkthdr ph{};
    ph.ts.tv_sec = 1700000000;
    ph.ts.tv_usec = static_cast<suseconds_t>(t_ns);
    ph.caplen = ph.len = static_cast<bpf_u_int32>(n);
    pcap_dump(reinterpret_cast<unsigned char*>(dumper), &ph, capture.data() + at + 2);
    at += 2 + n;
  }
  pcap_dump_close(dumper);
  pcap_close(dead);
  put("pcap", "read_reply", fileBytes(pcap_tmp));
  std::remove(pcap_tmp.c_str());
  return 0;
}
