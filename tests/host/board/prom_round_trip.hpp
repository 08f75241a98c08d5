// SPDX-License-Identifier: MIT
// Flashing over the network, end to end in process: the stock host's PROM sequences (board::Prom)
// over the 1394-over-UDP client, through a board stepper's PROM interface (the Verilated core's
// prom_if, or the model's model::PromIf), into the M25P16 model on its pins. An image is packed to
// .mcs, read back from the text, programmed across a sector boundary, verified by reading it back
// through the board, and compared with the flash model's own array. Used by prom_model_test.cpp
// and prom_rtl_test.cpp, for both interface-board builds: pgm1394 reads the identification and then
// needs nothing but the PROM registers, so a 4-channel "QLA1" board (which board::Board refuses:
// petmoco's host needs 8 channels) is flashed with a plain client, as the 8-channel one is.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "petmoco/board/mcs.hpp"
#include "petmoco/board/prom.hpp"
#include "petmoco/cosim/board_stepper.hpp"
#include "petmoco/cosim/core_transport.hpp"
#include "petmoco/error.hpp"
#include "petmoco/m25p16/m25p16.hpp"
#include "petmoco/net/client.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::test {

using board::kM25p16Id;
using board::Prom;
using board::PromImage;
using board::readMcs;
using board::writeMcs;

/// The datasheet's typical times divided by 1000 (behaviour unchanged).
inline m25p16::Timing fastFlash() {
  m25p16::Timing t;
  t.page_program_ps = 640'000;
  t.sector_erase_ps = 600'000'000;
  t.bulk_erase_ps = 13'000'000'000;
  t.write_status_ps = 1'300'000;
  return t;
}

/// Programs, verifies and reads back an image through `core` (board id 2) with `flash` on its
/// PROM pins, after checking that the board identifies as the build `core` simulates.
inline void programVerifyReadBack(cosim::BoardStepper& core, m25p16::M25p16& flash) {
  flash.load(0x00F000, std::vector<std::uint8_t>(0x3000, 0x00));  // old contents to erase
  flash.load(0x020000, std::vector<std::uint8_t>(16, 0x00));      // outside the image's sectors
  constexpr std::uint8_t kNode = 2;
  cosim::LinkConfig link;
  link.board_id = kNode;
  cosim::CoreDatagramHandler handler(core, link);
  net::InProcessTransport transport(handler);
  net::ClientConfig config;
  config.timeout = std::chrono::milliseconds(20);  // the stock host's
  net::Client client(transport, config);
  const bool qla = core.interfaceBoard() == cosim::InterfaceBoard::kQla;
  std::uint32_t version = 0, status = 0;
  ASSERT_EQ(client.readQuadlet(kNode, proto::board_reg::kVersion, version), net::Status::kOk);
  ASSERT_EQ(client.readQuadlet(kNode, proto::board_reg::kStatus, status), net::Status::kOk);
  EXPECT_EQ(version, qla ? proto::kHardwareVersionQla1 : proto::kHardwareVersionDqla);
  EXPECT_EQ(status >> 28, qla ? 4u : 8u) << "STATUS [31:28]: the channel count";
  EXPECT_EQ((status >> 24) & 0xFu, kNode);
  ASSERT_EQ(client.writeQuadlet(kNode, proto::board_reg::kTimeout, 0), net::Status::kOk);  // off
  // Requests at least a minimum frame apart, as on a real link.
  handler.link().idle_cycles_before_request = 256;

  Prom prom(client, kNode);
  EXPECT_EQ(prom.readId(), kM25p16Id);
  EXPECT_EQ(prom.readStatus(), 0u);

  PromImage image;
  image.base = 0x00FE80;  // 384 bytes before the sector boundary at 0x010000, 1.6 KiB after it
  image.bytes.resize(2000);
  std::mt19937 rng(15);
  for (auto& v : image.bytes) v = static_cast<std::uint8_t>(rng() & 0xFFu);
  const PromImage packed = readMcs(writeMcs(image));
  ASSERT_EQ(packed.base, image.base);
  ASSERT_EQ(packed.bytes, image.bytes);

  std::vector<std::string> phases;
  prom.program(packed, [&](const char* phase, std::size_t, std::size_t) {
    if (phases.empty() || phases.back() != phase) phases.emplace_back(phase);
  });
  EXPECT_EQ(phases, (std::vector<std::string>{"erase", "program", "verify"}));

  // The flash model's own array: the image, erased (0xFF) around it in the two sectors.
  const auto& mem = flash.memory();
  for (std::size_t k = 0; k < image.bytes.size(); ++k) {
    ASSERT_EQ(mem[image.base + k], image.bytes[k]) << "flash byte " << std::hex << image.base + k;
  }
  EXPECT_EQ(mem[0x00F000], 0xFF);  // sectors 0 and 1 are erased whole (as pgm1394 does)
  EXPECT_EQ(mem[0x011000], 0xFF);
  EXPECT_EQ(mem[0x01FFFF], 0xFF);
  EXPECT_EQ(mem[0x020000], 0x00) << "sector 2 is not touched";
  EXPECT_TRUE(flash.violations().empty()) << flash.violations().front();
  EXPECT_EQ(flash.counters().sector_erases, 2u);
  EXPECT_EQ(flash.counters().page_programs, 9u);  // 0xFE00 .. 0x10600 in 256-byte pages
  EXPECT_EQ(flash.counters().ignored_busy, 0u);
  EXPECT_EQ(flash.counters().ignored_framing, 0u);

  // Read back through the board, unaligned and across pages.
  const std::vector<std::uint8_t> back = prom.read(image.base + 3, 700);
  ASSERT_EQ(back.size(), 700u);
  EXPECT_TRUE(std::equal(back.begin(), back.end(), image.bytes.begin() + 3));
  EXPECT_EQ(handler.counters().wedged, 0u);

  // What the stock host refuses to do, refused here too.
  EXPECT_THROW(prom.programPage(0x100, image.bytes.data(), 6), ConfigError);
  EXPECT_THROW(prom.programPage(0x1F0, image.bytes.data(), 32), ConfigError);
  EXPECT_THROW(prom.read(0x1FFF00, 512), ConfigError);
}

}  // namespace petmoco::test
