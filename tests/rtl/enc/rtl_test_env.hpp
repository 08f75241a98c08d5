// SPDX-License-Identifier: MIT
// Settings shared by the RTL-vs-model tests: cycle budget and seed from the environment.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>

namespace petmoco::test {

/// A run's length from the environment variable `name` (decimal), or `fallback` when it is unset
/// or empty (the soak runs set these to make the randomized comparisons longer).
inline std::uint64_t envCount(const char* name, std::uint64_t fallback) {
  if (const char* v = std::getenv(name); v != nullptr && *v != '\0') {
    return std::strtoull(v, nullptr, 10);
  }
  return fallback;
}

/// Cycles for a randomized run: `ci_default`, or PETMOCO_ENC_CYCLES if set (the soak run sets
/// 10^9).
inline std::uint64_t cycleBudget(std::uint64_t ci_default) {
  return envCount("PETMOCO_ENC_CYCLES", ci_default);
}

/// Base seed: PETMOCO_SEED if set (to replay a failure), else a fixed one.
inline std::uint64_t baseSeed() {
  if (const char* v = std::getenv("PETMOCO_SEED"); v != nullptr && *v != '\0') {
    return std::strtoull(v, nullptr, 0);
  }
  return 0x5EED'2026ull;
}

/// A register value printed as hex, for failure messages.
inline std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace petmoco::test
