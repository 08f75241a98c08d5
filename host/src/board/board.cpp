// SPDX-License-Identifier: MIT
// Board: discovery as the stock dVRK host does it, register access and the feedback read.
#include "petmoco/board/board.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

#include "petmoco/error.hpp"
#include "petmoco/net/udp_transport.hpp"

namespace petmoco::board {
namespace {

using net::Destination;
using net::Status;
namespace reg = proto::board_reg;

const char* boardRegName(std::uint16_t address) {
  switch (address) {
    case reg::kStatus:
      return "STATUS";
    case reg::kPhyCtrl:
      return "PHYCTRL";
    case reg::kVersion:
      return "VERSION";
    case reg::kFVersion:
      return "FVERSION";
    case reg::kIpAddr:
      return "IPADDR";
    case reg::kEthRes:
      return "ETHRES";
    case reg::kDebug:
      return "DEBUG";
    default:
      return "register";
  }
}

std::string hex(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", v);
  return text;
}

/// Throws the petmoco exception that matches a failed request.
[[noreturn]] void throwFor(Status s, const std::string& what, std::chrono::microseconds timeout) {
  switch (s) {
    case Status::kTimeout: {
      char ms[32];
      std::snprintf(ms, sizeof ms, "%g", static_cast<double>(timeout.count()) / 1000.0);
      throw TimeoutError(what + ": no reply within " + ms + " ms");
    }
    case Status::kDroppedByBoard:
      throw ProtocolError(what + ": the board dropped the request (extra-data-only reply)");
    case Status::kSendFailed:
      throw NetworkError(what + ": the request could not be sent");
    case Status::kReceiveFailed:
      throw NetworkError(what + ": receiving the reply failed");
    case Status::kBadArgument:
    case Status::kOk:
      break;
  }
  throw ConfigError(what + ": bad argument");
}

bool acceptedHardware(std::uint32_t v) {
  return v == proto::kHardwareVersionQla1 || v == proto::kHardwareVersionDqla ||
         v == proto::kHardwareVersionDra1 || v == proto::kHardwareVersionBcfg ||
         v == proto::kHardwareVersionTest;
}

ReadStatus readStatusOf(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return ReadStatus::kOk;
    case Status::kTimeout:
      return ReadStatus::kTimeout;
    case Status::kDroppedByBoard:
      return ReadStatus::kDroppedByBoard;
    case Status::kSendFailed:
      return ReadStatus::kSendFailed;
    case Status::kReceiveFailed:
    case Status::kBadArgument:
      break;
  }
  return ReadStatus::kReceiveFailed;
}

void checkChannel(int channel, const char* what) {
  if (channel < 1 || channel > kNumChannels) {
    throw ConfigError(std::string(what) + ": channel " + std::to_string(channel) + " is not 1.." +
                      std::to_string(kNumChannels));
  }
}

}  // namespace

std::string hardwareName(std::uint32_t version) {
  std::string name(4, '?');
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((version >> (24 - 8 * i)) & 0xFFu);
    if (c >= 0x20 && c < 0x7F) name[static_cast<std::size_t>(i)] = c;
  }
  return name;
}

IndexStatus decodeIndexStatus(std::uint32_t v) noexcept {
  IndexStatus s;
  s.error_count = static_cast<std::uint16_t>(v >> 16);
  s.error = (v & (1u << 15)) != 0;
  s.homed = (v & (1u << 9)) != 0;
  s.armed = (v & (1u << 8)) != 0;
  s.index_level = (v & (1u << 7)) != 0;
  s.b_level = (v & (1u << 6)) != 0;
  s.a_level = (v & (1u << 5)) != 0;
  s.index_valid = (v & (1u << 4)) != 0;
  s.index_count = static_cast<std::uint8_t>(v & 0xFu);
  return s;
}

BoardInfo discover(net::Transport& transport, std::uint32_t board_ip, const BoardOptions& options) {
  const std::string where = "board discovery (" + net::formatIpv4(board_ip) + ")";
  if (options.discovery_attempts < 1 || options.discovery_timeout.count() <= 0) {
    throw ConfigError(where + ": discovery needs at least one attempt and a positive timeout");
  }
  if (options.board_id > 15) {
    throw ConfigError(where + ": board id " + std::to_string(options.board_id) + " is not 0..15");
  }
  char timeout_ms[32];
  std::snprintf(timeout_ms, sizeof timeout_ms, "%g",
                static_cast<double>(options.discovery_timeout.count()) / 1000.0);
  const int attempts = options.discovery_attempts;
  // "no reply from node N in X ms after K attempts" (the reason, with what was asked).
  const auto no_reply = [&](int node, const std::string& what) {
    return where + ": no reply from node " + std::to_string(node) + " in " + timeout_ms +
           " ms after " + std::to_string(attempts) + (attempts == 1 ? " attempt" : " attempts") +
           " (" + what + ")";
  };
  // A read tried `attempts` times while it times out; any other failure ends it.
  const auto read_with_retries = [&](net::Client& client, int node, std::uint16_t address,
                                     Destination dest, std::uint32_t& value) {
    Status s = Status::kTimeout;
    for (int k = 0; k < attempts && s == Status::kTimeout; ++k) {
      s = client.readQuadlet(static_cast<std::uint8_t>(node), address, value, dest);
    }
    return s;
  };
  // The stock host sets NOFORWARD on the discovery broadcasts (bridge mode, EthUdpPort of
  // jhu-cisst/mechatronics-software).
  net::ClientConfig bc_config;
  bc_config.timeout = options.discovery_timeout;
  bc_config.fw_flags = proto::kFwCtrlNoForward;
  bc_config.tl_quarantine = options.tl_quarantine;
  net::Client bc(transport, bc_config);
  const auto broadcast_read = [&](std::uint16_t address) {
    std::uint32_t value = 0;
    const Status s =
        read_with_retries(bc, proto::kBroadcastNode, address, Destination::kBroadcast, value);
    if (s == Status::kTimeout) {
      throw TimeoutError(no_reply(proto::kBroadcastNode,
                                  std::string("broadcast read of ") + boardRegName(address) +
                                      ", register " + std::to_string(address) +
                                      "; is the board powered and on this network? a board "
                                      "simulator must also listen on the broadcast address"));
    }
    if (s != Status::kOk) {
      throwFor(s, where + ", broadcast read of " + boardRegName(address),
               options.discovery_timeout);
    }
    return value;
  };
  if (options.assign_ip) {
    const Status s =
        bc.writeQuadlet(proto::kBroadcastNode, reg::kIpAddr,
                        proto::ipAddressRegisterValue(board_ip), Destination::kBroadcast);
    if (s != Status::kOk) throwFor(s, where + ", broadcast write of IPADDR", options.timeout);
    if (options.ip_settle.count() > 0) std::this_thread::sleep_for(options.ip_settle);
  }
  const std::uint32_t version_bc = broadcast_read(reg::kVersion);
  // Row 3 of the stock sequence: a PHY request (the board keeps the value, nothing else).
  bc.writeQuadlet(proto::kBroadcastNode, reg::kPhyCtrl, 0, Destination::kBroadcast);
  const std::uint32_t status_bc = broadcast_read(reg::kStatus);
  broadcast_read(reg::kFVersion);
  broadcast_read(reg::kEthRes);
  if (!acceptedHardware(version_bc)) {
    throw ProtocolError(where + ": hardware version " + hex(version_bc) + " (\"" +
                        hardwareName(version_bc) +
                        "\") is not one the dVRK host accepts (QLA1, dRA1, DQLA, BCFG, TEST)");
  }

  BoardInfo info;
  const int answering_id = static_cast<int>((status_bc >> 24) & 0xFu);
  info.board_id = options.board_id >= 0 ? static_cast<std::uint8_t>(options.board_id)
                                        : static_cast<std::uint8_t>(answering_id);
  // Unicast scan of the one node (row 7), flags 0 as in bridge mode.
  net::ClientConfig uc_config = bc_config;
  uc_config.fw_flags = 0;
  net::Client uc(transport, uc_config);
  const auto unicast_read = [&](std::uint16_t address) {
    std::uint32_t value = 0;
    const Status s = read_with_retries(uc, info.board_id, address, Destination::kUnicast, value);
    if (s == Status::kTimeout) {
      // The rotary-switch hint only when the asked id differs from the one that answered the
      // broadcast; otherwise the board is there, just slow (or its replies are lost).
      const std::string hint =
          info.board_id != answering_id
              ? "; the broadcast STATUS came from board " + std::to_string(answering_id) + ": is " +
                    std::to_string(info.board_id) + " its rotary-switch id?"
              : "; the board answered the broadcasts, so it is slow or losing replies: raise the "
                "discovery timeout";
      throw TimeoutError(
          no_reply(info.board_id, std::string("read of ") + boardRegName(address) + hint));
    }
    if (s != Status::kOk) {
      throwFor(s,
               where + ", read of " + boardRegName(address) + " from board " +
                   std::to_string(info.board_id),
               options.discovery_timeout);
    }
    return value;
  };
  info.hardware = unicast_read(reg::kVersion);
  info.hardware_name = hardwareName(info.hardware);
  info.firmware = unicast_read(reg::kFVersion);
  info.ethres = unicast_read(reg::kEthRes);
  info.status = unicast_read(reg::kStatus);
  info.debug = unicast_read(reg::kDebug);
  info.ip_register = unicast_read(reg::kIpAddr);
  const std::uint32_t fpga_bits = info.ethres >> 30;
  info.fpga_version = fpga_bits == 2u ? 2 : (fpga_bits == 1u ? 3 : 1);
  info.num_channels = static_cast<int>(info.status >> 28);
  if (!acceptedHardware(info.hardware)) {
    throw ProtocolError(where + ": board " + std::to_string(info.board_id) +
                        " reports hardware version " + hex(info.hardware));
  }
  if (((info.status >> 24) & 0xFu) != info.board_id) {
    throw ProtocolError(where + ": board " + std::to_string(info.board_id) + " reports id " +
                        std::to_string((info.status >> 24) & 0xFu) + " in STATUS [27:24]");
  }
  if (info.firmware != proto::kFirmwareVersion) {
    throw ProtocolError(where + ": firmware version " + std::to_string(info.firmware) +
                        "; this library decodes the Rev 7 layout only");
  }
  if (info.num_channels != kNumChannels) {
    throw ProtocolError(where + ": the board reports " + std::to_string(info.num_channels) +
                        " channels (STATUS [31:28]); the 60-quadlet block needs 8 (\"DQLA\")");
  }
  return info;
}

std::unique_ptr<Board> Board::open(const std::string& ip, std::uint16_t port,
                                   const BoardOptions& options) {
  std::uint32_t board_ip = 0;
  if (!net::parseIpv4(ip, board_ip)) {
    throw ConfigError("Board::open: '" + ip + "' is not an IPv4 address");
  }
  net::UdpConfig config;
  config.server_ip = ip;
  config.server_port = port;
  auto transport = std::make_unique<net::UdpTransport>(config);
  net::Transport& ref = *transport;
  return std::unique_ptr<Board>(new Board(std::move(transport), ref, board_ip, options));
}

Board::Board(net::Transport& transport, std::uint32_t board_ip, const BoardOptions& options)
    : Board(nullptr, transport, board_ip, options) {}

Board::Board(std::unique_ptr<net::Transport> owned, net::Transport& transport,
             std::uint32_t board_ip, const BoardOptions& options)
    : owned_transport_(std::move(owned)),
      transport_(transport),
      options_(options),
      info_(discover(transport, board_ip, options)),
      client_(transport_,
              [&] {
                net::ClientConfig c;
                c.timeout = options.timeout;
                c.tl_quarantine = options.tl_quarantine;
                return c;
              }()),
      current_timeout_(options.timeout) {}

Board::~Board() = default;

void Board::applyTimeout(std::chrono::microseconds timeout) noexcept {
  if (timeout != current_timeout_) {
    client_.setTimeout(timeout);
    current_timeout_ = timeout;
  }
}

std::uint16_t Board::channelAddress(int channel, ChannelReg reg) {
  checkChannel(channel, "Board");
  return proto::channelAddress(channel, static_cast<std::uint16_t>(reg));
}

net::Status Board::tryReadQuadlet(std::uint16_t address, std::uint32_t& value) noexcept {
  applyTimeout(options_.timeout);
  return client_.readQuadlet(node(), address, value);
}

net::Status Board::tryWriteQuadlet(std::uint16_t address, std::uint32_t value) noexcept {
  return client_.writeQuadlet(node(), address, value);
}

std::uint32_t Board::readQuadlet(std::uint16_t address) {
  std::uint32_t value = 0;
  const Status s = tryReadQuadlet(address, value);
  if (s != Status::kOk) {
    throwFor(s, "read of " + hex(address).substr(6) + " from board " + std::to_string(node()),
             options_.timeout);
  }
  return value;
}

std::uint32_t Board::readQuadlet(int channel, ChannelReg reg) {
  return readQuadlet(channelAddress(channel, reg));
}

void Board::writeQuadlet(std::uint16_t address, std::uint32_t value) {
  const Status s = tryWriteQuadlet(address, value);
  if (s != Status::kOk) throwFor(s, "write to board " + std::to_string(node()), options_.timeout);
}

void Board::writeQuadlet(int channel, ChannelReg reg, std::uint32_t value) {
  writeQuadlet(channelAddress(channel, reg), value);
}

void Board::readBlock(std::uint16_t address, std::uint32_t* quadlets, std::size_t nquads) {
  applyTimeout(options_.timeout);
  const Status s = client_.readBlock(node(), address, quadlets, nquads);
  if (s != Status::kOk) {
    throwFor(s,
             "block read of " + std::to_string(nquads) + " quadlets from board " +
                 std::to_string(node()),
             options_.timeout);
  }
}

void Board::preloadEncoder(int channel, std::int32_t counts) {
  checkChannel(channel, "preloadEncoder");
  const std::int32_t lo = -static_cast<std::int32_t>(proto::kEncMidRange);
  const std::int32_t hi = static_cast<std::int32_t>(proto::kEncMidRange) - 1;
  if (counts < lo || counts > hi) {
    throw ConfigError("preloadEncoder: " + std::to_string(counts) + " counts is outside " +
                      std::to_string(lo) + ".." + std::to_string(hi));
  }
  writeQuadlet(channel, ChannelReg::kLoad,
               static_cast<std::uint32_t>(counts + static_cast<std::int32_t>(proto::kEncMidRange)));
}

void Board::armIndexHoming(int channel, bool clear) {
  writeQuadlet(channel, ChannelReg::kIndexStatus, clear ? 0x101u : 0x100u);
}

void Board::clearIndex(int channel) { writeQuadlet(channel, ChannelReg::kIndexStatus, 0x1u); }

IndexStatus Board::readIndexStatus(int channel) {
  return decodeIndexStatus(readQuadlet(channel, ChannelReg::kIndexStatus));
}

std::uint16_t Board::setWatchdogPeriod(double seconds) {
  constexpr double kTick = 256.0 * kSysclkPeriodS;  // 5.208 us
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw ConfigError("setWatchdogPeriod: " + std::to_string(seconds) + " s is not a period");
  }
  const double ticks = std::round(seconds / kTick);
  if (ticks > 65535.0) {
    throw ConfigError("setWatchdogPeriod: " + std::to_string(seconds) + " s is above the maximum " +
                      std::to_string(65535.0 * kTick) + " s (0xFFFF ticks of 5.208 us)");
  }
  if (seconds > 0.0 && ticks < 1.0) {
    throw ConfigError("setWatchdogPeriod: " + std::to_string(seconds) +
                      " s is below one tick (5.208 us); 0 turns the watchdog off");
  }
  const auto value = static_cast<std::uint16_t>(ticks);
  writeQuadlet(BoardReg::kTimeout, value);
  return value;
}

double Board::readWatchdogPeriod() {
  return static_cast<double>(readQuadlet(BoardReg::kTimeout) & 0xFFFFu) * 256.0 * kSysclkPeriodS;
}

void Board::powerOn(bool amps) {
  writeQuadlet(BoardReg::kStatus, 0x000C0000u);            // power mask + value
  if (amps) writeQuadlet(BoardReg::kStatus, 0x00000F0Fu);  // amp masks + values
}

void Board::powerOff() { writeQuadlet(BoardReg::kStatus, 0x00080F00u); }

void Board::setRelay(bool on) { writeQuadlet(BoardReg::kStatus, on ? 0x00030000u : 0x00020000u); }

ReadStatus Board::readFeedback(Feedback& out) noexcept {
  applyTimeout(options_.feedback_timeout);
  const std::uint8_t* data = nullptr;
  ReadStatus r = readStatusOf(client_.readBlockRaw(node(), 0, proto::kPetmocoBlockBytes, data));
  if (r == ReadStatus::kOk) {
    r = decodeFeedback(data, proto::kPetmocoBlockBytes, options_.feedback, out);
    if (r == ReadStatus::kOk && out.board_id != node()) r = ReadStatus::kWrongBoard;
  }
  if (r != ReadStatus::kOk) {
    out.valid = false;
    out.read_status = r;
    out.failures = ++failures_;
    return r;
  }
  time_ticks_ += static_cast<std::uint64_t>(out.timestamp_ticks) + 1;
  out.time_ticks = time_ticks_;
  out.time_s = static_cast<double>(time_ticks_) * kSysclkPeriodS;
  out.sequence = ++sequence_;
  out.failures = failures_;
  return r;
}

}  // namespace petmoco::board
