// SPDX-License-Identifier: MIT
// Intel HEX (.mcs) writer and reader for PROM images.
#include "petmoco/board/mcs.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "petmoco/error.hpp"

namespace petmoco::board {
namespace {

void appendRecord(std::string& out, std::uint8_t type, std::uint16_t addr, const std::uint8_t* data,
                  std::size_t n) {
  char buf[16];
  unsigned sum = static_cast<unsigned>(n) + (addr >> 8) + (addr & 0xFFu) + type;
  std::snprintf(buf, sizeof buf, ":%02X%04X%02X", static_cast<unsigned>(n),
                static_cast<unsigned>(addr), static_cast<unsigned>(type));
  out += buf;
  for (std::size_t k = 0; k < n; ++k) {
    std::snprintf(buf, sizeof buf, "%02X", static_cast<unsigned>(data[k]));
    out += buf;
    sum += data[k];
  }
  std::snprintf(buf, sizeof buf, "%02X\r\n", (0x100u - (sum & 0xFFu)) & 0xFFu);
  out += buf;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw ProtocolError("mcs line " + std::to_string(line) + ": " + what);
}

}  // namespace

std::string writeMcs(const PromImage& image) {
  if (image.bytes.size() > 0x100000000ull - image.base) {
    throw ConfigError("writeMcs: the image runs past the 32-bit address space");
  }
  std::string out;
  std::uint32_t segment = 0xFFFFFFFFu;  // none emitted yet
  std::size_t k = 0;
  while (k < image.bytes.size()) {
    const std::uint64_t addr = std::uint64_t{image.base} + k;
    const auto seg = static_cast<std::uint32_t>(addr >> 16);
    if (seg != segment) {
      const std::uint8_t s[2] = {static_cast<std::uint8_t>(seg >> 8),
                                 static_cast<std::uint8_t>(seg)};
      appendRecord(out, 0x04, 0, s, 2);
      segment = seg;
    }
    // 16 bytes per record, never crossing a 64 KiB segment.
    const std::size_t to_segment_end = 0x10000u - static_cast<std::size_t>(addr & 0xFFFFu);
    const std::size_t n = std::min<std::size_t>({16, image.bytes.size() - k, to_segment_end});
    appendRecord(out, 0x00, static_cast<std::uint16_t>(addr & 0xFFFFu), image.bytes.data() + k, n);
    k += n;
  }
  appendRecord(out, 0x01, 0, nullptr, 0);
  return out;
}

PromImage readMcs(const std::string& text, std::size_t max_bytes) {
  std::map<std::uint32_t, std::uint8_t> bytes;
  std::uint32_t upper = 0;  // from type 04 (<< 16) or type 02 (<< 4)
  bool ended = false;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (ended) fail(lineno, "a record after the end-of-file record");
    if (line[0] != ':' || line.size() < 11 || (line.size() - 1) % 2 != 0) {
      fail(lineno, "not an Intel HEX record");
    }
    std::vector<std::uint8_t> rec;
    for (std::size_t k = 1; k + 1 < line.size(); k += 2) {
      const int hi = hexDigit(line[k]), lo = hexDigit(line[k + 1]);
      if (hi < 0 || lo < 0) fail(lineno, "bad hex digit");
      rec.push_back(static_cast<std::uint8_t>(hi << 4 | lo));
    }
    const std::size_t n = rec[0];
    if (rec.size() != n + 5) fail(lineno, "length field " + std::to_string(n) + " does not match");
    unsigned sum = 0;
    for (std::uint8_t b : rec) sum += b;
    if ((sum & 0xFFu) != 0) fail(lineno, "bad checksum");
    const std::uint32_t addr = static_cast<std::uint32_t>(rec[1]) << 8 | rec[2];
    const std::uint8_t type = rec[3];
    const std::uint8_t* data = rec.data() + 4;
    switch (type) {
      case 0x00:
        for (std::size_t k = 0; k < n; ++k) {
          const std::uint32_t a = upper + ((addr + static_cast<std::uint32_t>(k)) & 0xFFFFu);
          if (!bytes.emplace(a, data[k]).second) fail(lineno, "byte written twice");
        }
        break;
      case 0x01:
        ended = true;
        break;
      case 0x02:
        if (n != 2) fail(lineno, "segment address record of length " + std::to_string(n));
        upper = (static_cast<std::uint32_t>(data[0]) << 8 | data[1]) << 4;
        break;
      case 0x04:
        if (n != 2) fail(lineno, "linear address record of length " + std::to_string(n));
        upper = (static_cast<std::uint32_t>(data[0]) << 8 | data[1]) << 16;
        break;
      case 0x03:
      case 0x05:
        break;  // start addresses: no meaning for a flash image
      default:
        fail(lineno, "unknown record type " + std::to_string(type));
    }
  }
  if (!ended) fail(lineno, "no end-of-file record");
  PromImage image;
  if (bytes.empty()) return image;
  image.base = bytes.begin()->first;
  const std::uint64_t span = std::uint64_t{bytes.rbegin()->first} - image.base + 1;
  if (span > max_bytes) {
    throw ProtocolError("mcs: the image spans " + std::to_string(span) + " bytes, over " +
                        std::to_string(max_bytes));
  }
  image.bytes.assign(static_cast<std::size_t>(span), 0xFF);
  for (const auto& [a, v] : bytes) image.bytes[a - image.base] = v;
  return image;
}

}  // namespace petmoco::board
