// SPDX-License-Identifier: MIT
// petmoco-regs: register names and decoded fields (docs/registers.md, docs/board.md §7).
#include "regs_format.hpp"

#include <algorithm>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

#include "petmoco/board/board.hpp"
#include "petmoco/board/encoder_velocity.hpp"
#include "petmoco/proto/registers.hpp"
#include "petmoco/proto/rt_block.hpp"

namespace petmoco::regs {
namespace {

struct Named {
  const char* name;
  std::uint16_t offset;
};
constexpr Named kBoardRegs[] = {
    {"STATUS", 0},   {"PHYCTRL", 1}, {"PHYDATA", 2}, {"TIMEOUT", 3}, {"VERSION", 4}, {"TEMPSNS", 5},
    {"FVERSION", 7}, {"DIGIN", 10},  {"IPADDR", 11}, {"ETHRES", 12}, {"DEBUG", 15},
};
constexpr Named kChannelRegs[] = {
    {"ENC_LOAD", 4}, {"ENC_DATA", 5}, {"PERIOD", 6},       {"QTR1", 7},
    {"QTR5", 9},     {"RUN", 10},     {"INDEX_LATCH", 11}, {"INDEX_STATUS", 12},
};
constexpr const char* kCounterNames[proto::kNumCounters] = {
    "frames_received", "frames_sent",    "kDropMacError",  "kDropShort",       "kDropLong",
    "kDropNotOurMac",  "kDropEtherType", "kDropArp",       "kDropIpHeader",    "kDropIpChecksum",
    "kDropIpProtocol", "kDropIcmp",      "kDropUdpHeader", "kDropUdpChecksum", "kDropUdpPort",
    "kDropFwShort",    "kDropFwTcode",   "kDropFwLength",  "kDropFwDestBus",   "kDropFwNotOurNode",
    "kDropFwBusGen",   "kDropFwTooLong",
};

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char text[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  return text;
}

int bit(std::uint32_t v, int b) { return static_cast<int>((v >> b) & 1u); }

std::string timingFields(std::uint32_t v, bool period) {
  const std::uint32_t ticks = v & board::kVelCountMask;
  std::string s =
      format("ticks=%u (%.3f us) ovf=%d dir=%s", ticks, ticks * board::kSysclkPeriodS * 1e6,
             bit(v, 31), bit(v, 30) ? "up" : "down");
  if (period) {
    s += format(" dir_change=%d error=%d partial=%d", bit(v, 29), bit(v, 28), bit(v, 27));
  } else {
    s += format(" mask=0x%X", (v >> board::kQtrMaskShift) & 0xFu);
  }
  return s;
}

}  // namespace

std::string registerName(std::uint16_t address) {
  if (address >= proto::kCounterBase && address < proto::kCounterBase + proto::kNumCounters) {
    return counterName(address - proto::kCounterBase);
  }
  if ((address & 0xFF00) != 0) return "";
  const int channel = (address >> 4) & 0xF;
  const int offset = address & 0xF;
  if (channel == 0) {
    for (const auto& r : kBoardRegs) {
      if (r.offset == offset) return r.name;
    }
    return "";
  }
  if (channel > proto::kNumEncoders) return "";
  for (const auto& r : kChannelRegs) {
    if (r.offset == offset) return "ch" + std::to_string(channel) + "." + r.name;
  }
  return "";
}

std::optional<std::uint32_t> parseValue(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const std::string digits = hex ? text.substr(2) : text;
  if (digits.empty()) return std::nullopt;
  for (char c : digits) {
    if (!(hex ? std::isxdigit(static_cast<unsigned char>(c))
              : std::isdigit(static_cast<unsigned char>(c)))) {
      return std::nullopt;
    }
  }
  if (digits.size() > 10) return std::nullopt;
  const unsigned long long v = std::strtoull(digits.c_str(), nullptr, hex ? 16 : 10);
  if (v > 0xFFFFFFFFull) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

std::optional<std::uint16_t> parseAddress(const std::string& text) {
  if (const auto v = parseValue(text)) {
    if (*v > 0xFFFF) return std::nullopt;
    return static_cast<std::uint16_t>(*v);
  }
  const std::string u = upper(text);
  for (const auto& r : kBoardRegs) {
    if (u == r.name) return r.offset;
  }
  if (u.size() > 4 && u.compare(0, 2, "CH") == 0 && u[3] == '.') {
    const int channel = u[2] - '0';
    if (channel < 1 || channel > proto::kNumEncoders) return std::nullopt;
    for (const auto& r : kChannelRegs) {
      if (u.substr(4) == r.name) return proto::channelAddress(channel, r.offset);
    }
  }
  for (int k = 0; k < proto::kNumCounters; ++k) {
    if (u == upper(kCounterNames[k])) return static_cast<std::uint16_t>(0x4100 + k);
  }
  return std::nullopt;
}

const char* counterName(int k) {
  return k >= 0 && k < proto::kNumCounters ? kCounterNames[k] : "?";
}

std::string decodeFields(std::uint16_t address, std::uint32_t v, double counts_per_mm) {
  if ((address & 0xFF00) != 0) return "";
  const int channel = (address >> 4) & 0xF;
  const int offset = address & 0xF;
  const double cpm = counts_per_mm > 0 ? counts_per_mm : board::kDefaultCountsPerMm;
  if (channel == 0) {
    switch (offset) {
      case 0:
        return format(
            "channels=%u board=%u wdog_timeout=%d supply_good=%d power=%d relay_fb=%d relay=%d "
            "amp_status=0x%X amp_enable=0x%X",
            v >> 28, (v >> 24) & 0xFu, bit(v, 23), bit(v, 19), bit(v, 18), bit(v, 17), bit(v, 16),
            (v >> 8) & 0xFu, v & 0xFu);
      case 1:
        return format("last PHY request 0x%X", v);
      case 2:
        return format("gap_count=%u", v & 0x3Fu);
      case 3:
        return format("period=%u ticks (%.3f ms)%s", v & 0xFFFFu,
                      (v & 0xFFFFu) * 256.0 * board::kSysclkPeriodS * 1e3,
                      (v & 0xFFFFu) == 0 ? " off" : "");
      case 4:
        return "\"" + board::hardwareName(v) + "\"";
      case 5:
        return v == 0 ? "no sensor" : format("temp=0x%04X", v & 0xFFFFu);
      case 7:
        return format("rev=%u", v);
      case 10:
        return format("A=0x%02X B=0x%02X I=0x%02X (bit k = channel k+1)", v >> 24,
                      (v >> 16) & 0xFFu, (v >> 8) & 0xFFu);
      case 11:
        return v == 0xFFFFFFFFu ? "unassigned"
                                : format("ip=%u.%u.%u.%u", v & 0xFFu, (v >> 8) & 0xFFu,
                                         (v >> 16) & 0xFFu, v >> 24);
      case 12:
        return format(
            "fpga=%s init_ok=%d mac_err=%d ip_err=%d udp_err=%d fw_dest_err=%d last_udp=%d "
            "link=%d dropped=%u",
            (v >> 30) == 2 ? "V2" : ((v >> 30) == 1 ? "V3" : "V1"), bit(v, 29), bit(v, 28),
            bit(v, 27), bit(v, 26), bit(v, 25), bit(v, 20), bit(v, 19), v & 0xFFFFu);
      case 15:
        return v == 0 ? "0" : format("0x%X (the stock tools print it as a git suffix)", v);
      default:
        return "";
    }
  }
  if (channel > proto::kNumEncoders) return "";
  switch (offset) {
    case 4: {
      const std::int32_t c = proto::positionCounts(v);
      return format("preload=%d (%.3f mm)", c, c / cpm);
    }
    case 5: {
      const std::int32_t c = proto::positionCounts(v);
      return format("count=%d (%.3f mm) overflow=%d", c, c / cpm, bit(v, 24));
    }
    case 6: {
      const board::EncoderVelocity e = board::decodeEncoderVelocity(v, 0, 0, 0);
      return timingFields(v, true) + format(" v=%.3f mm/s", e.velocity_cps / cpm);
    }
    case 7:
    case 9:
      return timingFields(v, false);
    case 10:
      return format("ticks=%u (%.3f ms since the last edge) ovf=%d dir=%s",
                    v & board::kVelCountMask,
                    (v & board::kVelCountMask) * board::kSysclkPeriodS * 1e3, bit(v, 31),
                    bit(v, 30) ? "up" : "down");
    case 11: {
      if (v == 0) return "no index edge since reset";
      const proto::IndexLatch l = proto::decodeIndexLatch(v);
      const std::int32_t c = proto::positionCounts(l.count);
      return format("index_count=%u dir=%s overflow=%d count=%d (%.3f mm)", l.index_count,
                    l.direction ? "up" : "down", l.overflow ? 1 : 0, c, c / cpm);
    }
    case 12: {
      const board::IndexStatus s = board::decodeIndexStatus(v);
      return format(
          "error_count=%u error=%d homed=%d armed=%d I=%d B=%d A=%d index_valid=%d "
          "index_count=%u",
          s.error_count, s.error, s.homed, s.armed, s.index_level, s.b_level, s.a_level,
          s.index_valid, s.index_count);
    }
    default:
      return "";
  }
}

}  // namespace petmoco::regs
