// SPDX-License-Identifier: MIT
// A counting global operator new for the allocation tests and benchmarks: per thread (so gtest's
// own threads and other tests do not disturb a measurement) and for the whole process.
#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
thread_local std::uint64_t g_allocations = 0;
std::atomic<std::uint64_t> g_all_allocations{0};

void count() noexcept {
  ++g_allocations;
  g_all_allocations.fetch_add(1, std::memory_order_relaxed);
}
void* allocate(std::size_t size) {
  count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* allocateAligned(std::size_t size, std::align_val_t align) {
  count();
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* allocateNothrow(std::size_t size) noexcept {
  count();
  return std::malloc(size == 0 ? 1 : size);
}
}  // namespace

namespace petmoco::test {
std::uint64_t allocationCount() noexcept { return g_allocations; }
std::uint64_t allocationCountAllThreads() noexcept {
  return g_all_allocations.load(std::memory_order_relaxed);
}
}  // namespace petmoco::test

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocateNothrow(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return allocateNothrow(size);
}
void* operator new(std::size_t size, std::align_val_t a) { return allocateAligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocateAligned(size, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
