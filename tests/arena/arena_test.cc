// Arena: one block (owned or borrowed), planned head, persistent tail, errors instead of
// overruns, and no heap after creation.
#include "runtime/arena/arena.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "tests/support/allocation_counter.h"

namespace t2mx {
namespace arena {
namespace {

bool contains(const Status& status, const char* text) {
  return std::string(status.message()).find(text) != std::string::npos;
}

std::uintptr_t address(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p);
}

TEST(Arena, AllocateMakesExactlyOneAlignedAllocationOfTheCapacity) {
  test_support::AllocationCounter counter;
  Result<Arena> arena = Arena::allocate(1000);
  const test_support::HeapCount made = counter.count();
  ASSERT_TRUE(arena.ok()) << arena.status().message();
  EXPECT_EQ(made.allocations, 1u);
  // libstdc++'s aligned operator new rounds the size up to the alignment for aligned_alloc.
  EXPECT_GE(made.bytes, 1000u);
  EXPECT_LT(made.bytes, 1000u + Arena::kBaseAlignment);
  EXPECT_EQ(arena->capacity(), 1000u);
  EXPECT_TRUE(arena->owns_memory());
  EXPECT_EQ(address(arena->base()) % Arena::kBaseAlignment, 0u);
  EXPECT_EQ(arena->used_bytes(), 0u);
  EXPECT_EQ(arena->free_bytes(), 1000u);

  test_support::AllocationCounter release;
  { const Arena last_owner = std::move(arena.value()); }
  const test_support::HeapCount released = release.count();
  EXPECT_EQ(released.deallocations, 1u);
  EXPECT_EQ(released.allocations, 0u);
}

TEST(Arena, AllocateHonoursALargerBaseAlignment) {
  Result<Arena> arena = Arena::allocate(64, 4096);
  ASSERT_TRUE(arena.ok());
  EXPECT_EQ(address(arena->base()) % 4096, 0u);
  EXPECT_EQ(arena->base_alignment(), 4096u);
}

TEST(Arena, BaseAlignmentBelowACacheLineOrNotAPowerOfTwoIsRejected) {
  EXPECT_EQ(Arena::allocate(64, 32).status().code(), StatusCode::kInvalidArgument);
  Result<Arena> odd = Arena::allocate(64, 96);
  EXPECT_EQ(odd.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(odd.status(), "base_alignment 96")) << odd.status().message();
}

TEST(Arena, WrapBorrowsTheCallersBufferWithoutAllocating) {
  alignas(64) static std::uint8_t buffer[512];
  test_support::AllocationCounter counter;
  Result<Arena> arena = Arena::wrap(buffer, sizeof(buffer));
  EXPECT_EQ(counter.allocations(), 0u);
  ASSERT_TRUE(arena.ok()) << arena.status().message();
  EXPECT_EQ(arena->base(), buffer);
  EXPECT_EQ(arena->capacity(), sizeof(buffer));
  EXPECT_FALSE(arena->owns_memory());
}

TEST(Arena, MisalignedCallerBufferIsRejectedByName) {
  alignas(64) static std::uint8_t buffer[256];
  Result<Arena> arena = Arena::wrap(buffer + 8, 128);
  EXPECT_EQ(arena.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(arena.status(), "buffer")) << arena.status().message();
  EXPECT_TRUE(contains(arena.status(), "not aligned to 64")) << arena.status().message();
}

TEST(Arena, NullCallerBufferWithCapacityIsRejected) {
  Result<Arena> arena = Arena::wrap(nullptr, 64);
  EXPECT_EQ(arena.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(arena.status(), "buffer is null")) << arena.status().message();
}

TEST(Arena, PlannedRegionLargerThanTheArenaIsExhaustion) {
  Result<Arena> arena = Arena::allocate(256);
  ASSERT_TRUE(arena.ok());
  Status status = arena->reserve_planned(300, "gpt activations");
  EXPECT_EQ(status.code(), StatusCode::kArenaExhausted);
  EXPECT_TRUE(contains(status, "'gpt activations' asked for 300 bytes, 256 of 256 bytes left"))
      << status.message();
  EXPECT_EQ(arena->planned_bytes(), 0u);
}

TEST(Arena, PersistentAllocationsComeFromTheTailAligned) {
  // A base aligned to 256 makes the offsets of 256-aligned requests predictable.
  Result<Arena> arena = Arena::allocate(1024, 256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->reserve_planned(100, "plan").is_ok());
  Result<void*> a = arena->allocate_persistent(10, 1, "a");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(static_cast<std::uint8_t*>(a.value()), arena->base() + 1014);
  Result<void*> b = arena->allocate_persistent(100, 256, "b");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(address(b.value()) % 256, 0u);
  EXPECT_LE(static_cast<std::uint8_t*>(b.value()) + 100, static_cast<std::uint8_t*>(a.value()));
  EXPECT_GE(static_cast<std::uint8_t*>(b.value()), arena->base() + 100);
  EXPECT_EQ(arena->persistent_bytes(), 1024u - 768u);
  EXPECT_EQ(arena->used_bytes(), 100u + 256u);
  EXPECT_EQ(arena->free_bytes(), 768u - 100u);
}

TEST(Arena, RunningOutOfPersistentSpaceIsAnErrorNamingWhatAskedAndWhatWasLeft) {
  Result<Arena> arena = Arena::allocate(256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->allocate_persistent(200, 1, "rig output").ok());
  Result<void*> more = arena->allocate_persistent(100, 1, "decoder ring");
  EXPECT_EQ(more.status().code(), StatusCode::kArenaExhausted);
  EXPECT_TRUE(contains(more.status(),
                       "'decoder ring' asked for 100 bytes aligned to 1, 56 of 256 "
                       "bytes left"))
      << more.status().message();
  // A failed request changes nothing; a request that fits still succeeds.
  EXPECT_EQ(arena->used_bytes(), 200u);
  EXPECT_TRUE(arena->allocate_persistent(56, 1, "last bytes").ok());
  EXPECT_EQ(arena->free_bytes(), 0u);
  EXPECT_EQ(arena->allocate_persistent(1, 1, "one more").status().code(),
            StatusCode::kArenaExhausted);
}

TEST(Arena, AlignmentPaddingThatReachesThePlannedRegionIsExhaustion) {
  Result<Arena> arena = Arena::allocate(256, 256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->reserve_planned(100, "plan").is_ok());
  // 150 bytes fit in the 156 free, but aligned to 128 they would start at 0, inside the plan.
  Result<void*> r = arena->allocate_persistent(150, 128, "aligned");
  EXPECT_EQ(r.status().code(), StatusCode::kArenaExhausted);
  EXPECT_EQ(arena->persistent_bytes(), 0u);
}

TEST(Arena, PlanThatWouldCoverPersistentDataIsExhaustion) {
  Result<Arena> arena = Arena::allocate(256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->allocate_persistent(100, 1, "kept").ok());
  EXPECT_EQ(arena->reserve_planned(157, "plan").code(), StatusCode::kArenaExhausted);
  EXPECT_TRUE(arena->reserve_planned(156, "plan").is_ok());
}

TEST(Arena, PlannedAccessOutsideThePlannedRegionIsOutOfRange) {
  Result<Arena> arena = Arena::allocate(256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->reserve_planned(128, "plan").is_ok());
  Result<void*> inside = arena->planned(64, 64, "last");
  ASSERT_TRUE(inside.ok());
  EXPECT_EQ(inside.value(), arena->base() + 64);
  Result<void*> beyond = arena->planned(64, 65, "too long");
  EXPECT_EQ(beyond.status().code(), StatusCode::kOutOfRange);
  EXPECT_TRUE(contains(beyond.status(), "'too long' at offset 64, 65 bytes"))
      << beyond.status().message();
  // An offset that would wrap around is caught, not wrapped.
  EXPECT_EQ(arena->planned(SIZE_MAX, 2, "wrap").status().code(), StatusCode::kOutOfRange);
}

TEST(Arena, TypedPlannedSpanChecksAlignmentAndOverflow) {
  Result<Arena> arena = Arena::allocate(256);
  ASSERT_TRUE(arena.ok());
  ASSERT_TRUE(arena->reserve_planned(256, "plan").is_ok());
  Result<Span<float>> floats = arena->planned_span<float>(64, 16, "floats");
  ASSERT_TRUE(floats.ok());
  EXPECT_EQ(floats->size, 16u);
  EXPECT_EQ(static_cast<void*>(floats->data), arena->base() + 64);
  Result<Span<float>> odd = arena->planned_span<float>(2, 4, "odd");
  EXPECT_EQ(odd.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(odd.status(), "'odd'")) << odd.status().message();
  EXPECT_EQ(arena->planned_span<double>(0, SIZE_MAX / 4, "huge").status().code(),
            StatusCode::kInvalidArgument);
}

TEST(Arena, AccessorsAndErrorsAllocateNothing) {
  Result<Arena> made = Arena::allocate(4096);
  ASSERT_TRUE(made.ok());
  Arena& arena = made.value();
  Status reserved;
  bool all_ok = true;
  std::size_t used = 0;
  EXPECT_NO_HEAP_ALLOCATION({
    reserved = arena.reserve_planned(2048, "plan");
    Result<void*> p = arena.planned(0, 2048, "whole plan");
    Result<Span<std::int32_t>> s = arena.planned_span<std::int32_t>(1024, 256, "ints");
    Result<Span<float>> tail = arena.allocate_persistent_span<float>(100, "kept");
    Result<void*> exhausted = arena.allocate_persistent(1 << 20, 64, "too much");
    Result<void*> outside = arena.planned(4000, 10, "outside");
    all_ok = p.ok() && s.ok() && tail.ok() && !exhausted.ok() && !outside.ok();
    used = arena.used_bytes() + arena.free_bytes() + arena.capacity();
  });
  EXPECT_TRUE(reserved.is_ok());
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(used, 4096u + 4096u);
}

TEST(Arena, MovingKeepsTheBlockAndEmptiesTheSource) {
  Result<Arena> made = Arena::allocate(128);
  ASSERT_TRUE(made.ok());
  Arena first = std::move(made.value());
  ASSERT_TRUE(first.reserve_planned(64, "plan").is_ok());
  std::uint8_t* base = first.base();
  std::memset(base, 0x5a, 64);
  Arena second;
  second = std::move(first);
  EXPECT_EQ(second.base(), base);
  EXPECT_EQ(second.capacity(), 128u);
  EXPECT_EQ(second.planned_bytes(), 64u);
  EXPECT_TRUE(second.owns_memory());
  EXPECT_EQ(base[63], 0x5a);
  EXPECT_EQ(first.base(),
            nullptr);  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_EQ(first.capacity(), 0u);
  EXPECT_FALSE(first.owns_memory());
}

TEST(Arena, ZeroCapacityArenaAllocatesNothingAndRejectsEveryByte) {
  test_support::AllocationCounter counter;
  Result<Arena> arena = Arena::allocate(0);
  ASSERT_TRUE(arena.ok());
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(arena->allocate_persistent(1, 1, "byte").status().code(), StatusCode::kArenaExhausted);
}

}  // namespace
}  // namespace arena
}  // namespace t2mx
