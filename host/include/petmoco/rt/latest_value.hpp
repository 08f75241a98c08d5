// SPDX-License-Identifier: MIT
// Lock-free exchange of the latest value between one writer and one reader (triple buffer).
#pragma once

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace petmoco::rt {

/// Single-producer single-consumer "latest value" mailbox: the writer publishes, the reader gets
/// the newest published value; older ones are overwritten. A triple buffer: the writer fills its
/// back slot and swaps it with the middle slot; the reader swaps its front slot with the middle
/// one when that holds something new. One atomic exchange per publish/read, wait-free, no locks, no
/// allocation, and no data race (every slot is owned by exactly one side at a time), so it also
/// holds types with Eigen members, which are not trivially copyable. T must be default-
/// constructible and copy-assignable without allocating or throwing (plain structs of fixed-size
/// Eigen types and arrays).
template <typename T>
class LatestValue {
  // Eigen's fixed-size assignment does not throw but is not declared noexcept, so only
  // copy-assignability is checked; T's assignment must not allocate or throw.
  static_assert(std::is_copy_assignable_v<T>, "T must be copy-assignable");
  static_assert(std::is_default_constructible_v<T>, "T must be default-constructible");

 public:
  /// Writer side: publishes a copy of `value`.
  void publish(const T& value) noexcept {
    slots_[back_].value = value;
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  /// Reader side: copies the newest value into `out` if one has been published since the last
  /// read. Returns true if `out` was updated with a new value.
  bool readNew(T& out) noexcept {
    if (!takeFresh()) return false;
    out = slots_[front_].value;
    return true;
  }

  /// Reader side: copies the newest value (new or the one read before) into `out`. False if
  /// nothing has ever been published.
  bool readLatest(T& out) noexcept {
    takeFresh();
    if (!has_value_) return false;
    out = slots_[front_].value;
    return true;
  }

  /// Number of publish() calls so far (any thread).
  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  bool takeFresh() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    has_value_ = true;
    return true;
  }

  struct alignas(64) Slot {
    T value{};
  };
  Slot slots_[3];
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;  // writer-owned
  std::atomic<std::uint64_t> published_{0};
  alignas(64) std::uint8_t front_ = 2;  // reader-owned
  bool has_value_ = false;
};

}  // namespace petmoco::rt
