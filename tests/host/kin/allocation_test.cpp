// SPDX-License-Identifier: MIT
// Proves the per-cycle kinematics calls allocate nothing: this test binary interposes malloc.
//
// glibc lets an executable define malloc/calloc/realloc/aligned allocation itself; libstdc++'s
// operator new and Eigen's aligned_malloc both end up here, so every heap allocation made by the
// process is counted. The counters forward to glibc's __libc_* entry points.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <random>

#include "petmoco/kin/forward_kinematics.hpp"
#include "test_util.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// AddressSanitizer owns malloc (tools/sanitize.sh): an executable that defines malloc itself
// bypasses it (its free then sees memory it never allocated) and runs instrumented code before
// the sanitizer is set up (a crash at start). There the counters are not built and the tests
// skip; the normal build runs them.
#if defined(__SANITIZE_ADDRESS__)
#define PETMOCO_COUNTS_MALLOC 0
#else
#define PETMOCO_COUNTS_MALLOC 1
extern "C" {
void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
}
#endif

namespace petmoco::kin {
namespace {

long allocations() { return g_allocations.load(std::memory_order_relaxed); }

TEST(KinAllocation, CounterSeesOperatorNew) {
  if (!PETMOCO_COUNTS_MALLOC) GTEST_SKIP() << "AddressSanitizer owns malloc in this build";
  const long before = allocations();
  auto* p = new std::array<double, 64>();
  const long after = allocations();
  delete p;
  EXPECT_EQ(after - before, 1);
}

TEST(KinAllocation, PerCycleCallsAllocateNothing) {
  if (!PETMOCO_COUNTS_MALLOC) GTEST_SKIP() << "AddressSanitizer owns malloc in this build";
  const StringPlatform platform = StringPlatform::proposedGeometry();
  std::mt19937_64 rng(9);
  std::vector<Pose> poses;
  for (int k = 0; k < 200; ++k) poses.push_back(test::randomEnvelopePose(rng));
  std::vector<Vector6> lengths;
  for (const Pose& p : poses) lengths.push_back(platform.lengths(p));
  ForwardKinematicsTracker tracker(platform);
  const Counts counts = {1, -2, 3, -4, 5, -6};
  Vector6 rates;
  rates << 1, 2, 3, 4, 5, 6;
  double sink = 0.0;  // keeps the optimiser from dropping the calls

  const long before = allocations();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    Vector6 l;
    Matrix6 j;
    platform.lengthsAndJacobian(poses[k], l, j);
    sink += l.sum() + j.sum() + platform.lengths(poses[k]).sum();
    sink += platform.twistFromStringRates(poses[k], rates).sum();
    sink += platform.stringRates(poses[k], rates).sum();
    sink += platform.lengthsFromCounts(counts).sum();
    const FkResult cold = solveForwardKinematics(platform, lengths[k], Pose::identity());
    const FkResult warm = tracker.update(lengths[k]);
    sink += cold.residual_mm + warm.condition + scaledCondition(j);
  }
  const long after = allocations();
  EXPECT_EQ(after - before, 0) << "allocations per call: "
                               << static_cast<double>(after - before) /
                                      static_cast<double>(poses.size());
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace petmoco::kin
