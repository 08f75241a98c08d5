// SPDX-License-Identifier: MIT
// Counts the calls of the global operator new (every form, aligned ones included; replaced in
// alloc_counter.cpp), on this thread and in the whole process. The one allocation counter of the
// tests and benchmarks: an executable that calls one of these gets the counting operator new.
#pragma once

#include <cstdint>

namespace petmoco::test {

/// Allocations made by this thread so far (other threads' work, e.g. a responder's, not charged).
std::uint64_t allocationCount() noexcept;

/// Allocations made by every thread of the process so far.
std::uint64_t allocationCountAllThreads() noexcept;

}  // namespace petmoco::test
