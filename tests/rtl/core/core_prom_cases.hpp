// SPDX-License-Identifier: MIT
// The PROM interface of the core RTL (prom_if) against the model's (model::PromIf beside the
// frame-level model), for either interface-board build (core_vs_model_test.cpp: 8-channel;
// core_qla_vs_model_test.cpp: QLA): every command, a READ and a command while it runs, an unknown
// opcode, a page-program block and a block quadlet out of order; once both are idle, registers 8
// (status) and 9 (result) and the 64-quadlet READ buffer at 0x2000 read the same.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core_frames.hpp"

namespace petmoco::test {

/// `h`: a BasicCoreHarness; `fw`: the request template (its label advances per request).
template <class Harness>
void promCommandsAndBlockWritesAgree(Harness& h, Fw& fw, int board) {
  auto nextTl = [&] { fw.tl = static_cast<std::uint8_t>((fw.tl + 1) & 0x3F); };
  auto settle = [&](const char* what) {
    for (std::uint64_t n = 0; n < 400000; ++n) {
      h.tick();
      if (n >= 2 && h.rtl().idle()) break;
    }
    return h.compareReplies(what);
  };
  auto waitPromIdle = [&] {
    for (int n = 0; n < 20000 && !h.promIdle(); ++n) h.tick();
    ASSERT_TRUE(h.promIdle());
  };
  auto readProm = [&](const char* what) {
    for (std::uint16_t reg : {std::uint16_t{0x0008}, std::uint16_t{0x0009}}) {
      nextTl();
      h.send(viaUdp(board, quadReadReq(fw, reg)));
      ASSERT_TRUE(settle(what)) << "register " << reg;
    }
    nextTl();
    h.send(viaUdp(board, blockReadReq(fw, 0x2000, 4 * 64)));
    ASSERT_TRUE(settle(what)) << "the READ buffer";
  };
  readProm("PROM registers after reset");
  for (std::uint32_t cmd : {0x9F000000u, 0x05000000u, 0xAB000000u, 0x03012340u, 0x0B000000u,
                            0x06000000u, 0x77000000u, 0x00000000u}) {
    nextTl();
    h.send(viaUdp(board, quadWriteReq(fw, 0x0008, cmd)));
    ASSERT_TRUE(settle("PROM command")) << std::hex << cmd;
    waitPromIdle();
    readProm("PROM registers after a command");
  }
  // A READ, then a command while it runs (error [24]).
  nextTl();
  h.send(viaUdp(board, quadWriteReq(fw, 0x0008, 0x03000000u)));
  nextTl();
  h.send(viaUdp(board, quadWriteReq(fw, 0x0008, 0x05000000u)));
  ASSERT_TRUE(settle("PROM command while busy"));
  waitPromIdle();
  readProm("PROM registers after a command while busy");
  // A page-program block (command and 16 quadlets), then one out of order (error [25]).
  std::vector<std::uint32_t> page(17);
  page[0] = 0x02000100u;
  for (std::size_t k = 1; k < page.size(); ++k)
    page[k] = 0x01020304u * static_cast<std::uint32_t>(k);
  nextTl();
  h.send(viaUdp(board, blockWriteReq(fw, 0x2000, page)));
  ASSERT_TRUE(settle("PROM page-program block"));
  waitPromIdle();
  readProm("PROM registers after a page program");
  nextTl();
  h.send(viaUdp(board, quadWriteReq(fw, 0x2005, 0x1u)));
  ASSERT_TRUE(settle("PROM block quadlet out of order"));
  waitPromIdle();
  readProm("PROM registers after a quadlet out of order");
}

}  // namespace petmoco::test
