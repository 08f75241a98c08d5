// SPDX-License-Identifier: MIT
// petmoco-regs: register names, address parsing and the decoded-field text of every register.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace petmoco::regs {

/// Name of a main-space register address ("STATUS", "ch3.ENC_DATA"), or "" if it has none.
std::string registerName(std::uint16_t address);
/// Parses "0x1A" (hex), "26" (decimal), a board register name ("TIMEOUT") or "chN.NAME"
/// ("ch3.ENC_DATA"), case-insensitive. Empty if it is none of these or above 0xFFFF.
std::optional<std::uint16_t> parseAddress(const std::string& text);
/// Parses a 32-bit value: "0x..." hex or decimal.
std::optional<std::uint32_t> parseValue(const std::string& text);
/// The decoded bit fields of `value` read at `address` ("count=-12 overflow=0 mm=-0.200"), "" if
/// the address has no known fields. `counts_per_mm` scales positions and speeds.
std::string decodeFields(std::uint16_t address, std::uint32_t value, double counts_per_mm);
/// Name of drop counter k (0x4100 + k), as in docs/board.md §7.
const char* counterName(int k);

}  // namespace petmoco::regs
