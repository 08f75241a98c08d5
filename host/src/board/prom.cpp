// SPDX-License-Identifier: MIT
// The stock host's PROM sequences over the 1394-over-UDP client.
#include "petmoco/board/prom.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::board {
namespace {

void check(net::Status s, const char* what) {
  switch (s) {
    case net::Status::kOk:
      return;
    case net::Status::kTimeout:
      throw TimeoutError(std::string("PROM: no reply to ") + what);
    case net::Status::kDroppedByBoard:
      throw ProtocolError(std::string("PROM: the board dropped ") + what);
    default:
      throw NetworkError(std::string("PROM: ") + what + ": " + net::statusName(s));
  }
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

void checkRange(std::uint32_t addr, std::size_t n, const char* what) {
  if (addr >= kPromSize || n > kPromSize - addr) {
    throw ConfigError(std::string("PROM: ") + what + " at " + hex(addr) + " + " +
                      std::to_string(n) + " bytes is outside the 2 MiB flash");
  }
}

}  // namespace

Prom::Prom(net::Client& client, std::uint8_t node, int poll_limit)
    : client_(client), node_(node), poll_limit_(poll_limit) {}

void Prom::command(std::uint32_t value) {
  check(client_.writeQuadlet(node_, kPromCommand, value), "a PROM command");
}

std::uint32_t Prom::readReg(std::uint16_t addr) {
  std::uint32_t v = 0;
  check(client_.readQuadlet(node_, addr, v), "a PROM register read");
  return v;
}

void Prom::waitIdle(const char* what) {
  for (int i = 0; i < poll_limit_; ++i) {
    const std::uint32_t s = readReg(kPromCommand);
    if ((s & 0xFu) == 0) {
      if ((s & 0xFF000000u) != 0) {
        throw ProtocolError(std::string("PROM: the interface reports error ") + hex(s) + " after " +
                            what);
      }
      return;
    }
  }
  throw TimeoutError(std::string("PROM: the interface stayed busy after ") + what);
}

std::uint32_t Prom::readId() {
  command(0x9F000000u);
  waitIdle("RDID");
  return readReg(kPromResult) & 0xFFFFFFu;
}

std::uint8_t Prom::readStatus() {
  command(0x05000000u);
  waitIdle("RDSR");
  return static_cast<std::uint8_t>(readReg(kPromResult));
}

void Prom::eraseSector(std::uint32_t addr) {
  checkRange(addr, 1, "sector erase");
  command(0x06000000u);
  command(0xD8000000u | addr);
  for (int i = 0; i < poll_limit_; ++i) {
    if (readStatus() == 0) return;
  }
  throw TimeoutError("PROM: sector erase at " + hex(addr) + " did not finish");
}

void Prom::programPage(std::uint32_t addr, const std::uint8_t* bytes, std::size_t n) {
  if (n == 0 || n > kPromPage || n % 4 != 0) {
    throw ConfigError("PROM: a page program takes 4..256 bytes in whole quadlets, not " +
                      std::to_string(n));
  }
  checkRange(addr, n, "page program");
  if ((addr % kPromPage) + n > kPromPage) {
    throw ConfigError("PROM: page program at " + hex(addr) + " of " + std::to_string(n) +
                      " bytes crosses a page boundary");
  }
  std::vector<std::uint32_t> q(1 + n / 4);
  q[0] = 0x02000000u | addr;
  for (std::size_t k = 0; k < n / 4; ++k) {
    q[1 + k] = static_cast<std::uint32_t>(bytes[4 * k]) << 24 |
               static_cast<std::uint32_t>(bytes[4 * k + 1]) << 16 |
               static_cast<std::uint32_t>(bytes[4 * k + 2]) << 8 | bytes[4 * k + 3];
  }
  command(0x06000000u);
  check(client_.writeBlock(node_, kPromBuffer, q.data(), q.size()), "the page-program block");
  waitIdle("a page program");
  const std::uint32_t sent = readReg(kPromResult);
  if (sent != q.size()) {
    throw ProtocolError("PROM: the interface sent " + std::to_string(sent) + " of " +
                        std::to_string(q.size()) + " quadlets of the page at " + hex(addr));
  }
  for (int i = 0; i < poll_limit_; ++i) {
    if ((readStatus() & 0x01u) == 0) return;
  }
  throw TimeoutError("PROM: page program at " + hex(addr) + " did not finish");
}

std::vector<std::uint8_t> Prom::read(std::uint32_t addr, std::size_t n) {
  checkRange(addr, n, "read");
  std::vector<std::uint8_t> out;
  out.reserve(n);
  std::uint32_t q[64];
  while (out.size() < n) {
    const auto a = static_cast<std::uint32_t>(addr + out.size());
    command(0x03000000u | a);
    waitIdle("READ");
    const std::uint32_t stored = readReg(kPromResult);
    if (stored != 64) {
      throw ProtocolError("PROM: READ stored " + std::to_string(stored) + " quadlets, not 64");
    }
    const std::size_t want = std::min<std::size_t>(256, n - out.size());
    const std::size_t nq = (want + 3) / 4;
    check(client_.readBlock(node_, kPromBuffer, q, nq), "the PROM buffer");
    for (std::size_t k = 0; k < want; ++k) {
      out.push_back(static_cast<std::uint8_t>(q[k / 4] >> (24 - 8 * (k % 4))));
    }
  }
  return out;
}

void Prom::program(const PromImage& image, const PromProgress& progress) {
  if (image.bytes.empty()) return;
  checkRange(image.base, image.bytes.size(), "image");
  // Whole pages from the first to the last touched, 0xFF outside the image.
  const std::uint32_t first = image.base & ~static_cast<std::uint32_t>(kPromPage - 1);
  const std::size_t end = image.base + image.bytes.size();
  const std::size_t last = (end + kPromPage - 1) & ~(kPromPage - 1);
  std::vector<std::uint8_t> pages(last - first, 0xFF);
  std::copy(image.bytes.begin(), image.bytes.end(), pages.begin() + (image.base - first));

  const std::uint32_t s0 = first & ~static_cast<std::uint32_t>(kPromSector - 1);
  const std::size_t nsect = (last - s0 + kPromSector - 1) / kPromSector;
  for (std::size_t s = 0; s < nsect; ++s) {
    if (progress) progress("erase", s, nsect);
    eraseSector(static_cast<std::uint32_t>(s0 + s * kPromSector));
  }
  for (std::size_t off = 0; off < pages.size(); off += kPromPage) {
    if (progress) progress("program", off, pages.size());
    const auto page = pages.begin() + static_cast<std::ptrdiff_t>(off);
    if (std::all_of(page, page + kPromPage, [](std::uint8_t b) { return b == 0xFF; })) continue;
    programPage(static_cast<std::uint32_t>(first + off), pages.data() + off, kPromPage);
  }
  if (progress) progress("verify", 0, image.bytes.size());
  const std::vector<std::uint8_t> back = read(image.base, image.bytes.size());
  const auto diff = std::mismatch(back.begin(), back.end(), image.bytes.begin());
  if (diff.first != back.end()) {
    const auto at = static_cast<std::uint32_t>(image.base + (diff.first - back.begin()));
    throw ProtocolError("PROM: verify failed at " + hex(at) + ": read " +
                        std::to_string(*diff.first) + ", wrote " + std::to_string(*diff.second));
  }
  if (progress) progress("verify", image.bytes.size(), image.bytes.size());
}

}  // namespace petmoco::board
