// ArenaLayout: named buffers planned once, then arenas (owned or borrowed) and typed spans per
// session, with errors for misuse and no heap after planning.
#include "runtime/arena/arena_layout.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>

#include "tests/support/allocation_counter.h"

namespace t2mx {
namespace arena {
namespace {

bool contains(const Status& status, const char* text) {
  return std::string(status.message()).find(text) != std::string::npos;
}

// A small model's step: an input, a hidden buffer that dies early, an output, and a cache that
// lives for the whole step.
struct StepLayout {
  ArenaLayout layout;
  BufferId input, hidden, output, cache;
  StepLayout() {
    input = layout.add_array<float>("step.input", 32, 0, 1);
    hidden = layout.add_array<float>("step.hidden", 128, 1, 2);
    output = layout.add_array<float>("step.output", 32, 2, 3);
    cache = layout.add_array<std::int8_t>("step.kv_cache", 1000, 0, 3);
  }
};

TEST(ArenaLayout, PlanReportsTotalsAndSpansOfLiveBuffersAreDisjoint) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  // Largest first: the cache (1000 B) at 0; hidden (512 B) meets it, so 1024 (next multiple of
  // 64); input and output (128 B) meet both, but never each other, so both take 1536.
  EXPECT_EQ(step.layout.buffer(step.cache).offset, 0u);
  EXPECT_EQ(step.layout.buffer(step.hidden).offset, 1024u);
  EXPECT_EQ(step.layout.buffer(step.input).offset, 1536u);
  EXPECT_EQ(step.layout.buffer(step.output).offset, 1536u);
  EXPECT_EQ(step.layout.required_bytes(), 1664u);
  EXPECT_EQ(step.layout.summary().lower_bound_bytes, 1000u + 512u + 128u);
  EXPECT_EQ(step.layout.required_alignment(), 64u);
  EXPECT_STREQ(step.layout.buffer(step.hidden).name, "step.hidden");

  Result<Arena> arena = step.layout.allocate_arena();
  ASSERT_TRUE(arena.ok()) << arena.status().message();
  EXPECT_EQ(arena->capacity(), 1664u);
  EXPECT_EQ(arena->planned_bytes(), 1664u);
  Result<Span<float>> input = step.layout.span<float>(arena.value(), step.input);
  Result<Span<float>> hidden = step.layout.span<float>(arena.value(), step.hidden);
  Result<Span<std::int8_t>> cache = step.layout.span<std::int8_t>(arena.value(), step.cache);
  ASSERT_TRUE(input.ok() && hidden.ok() && cache.ok());
  EXPECT_EQ(input->size, 32u);
  EXPECT_EQ(hidden->size, 128u);
  EXPECT_EQ(cache->size, 1000u);
  // Write every live buffer and read each back: none clobbers another.
  for (float& x : *input) x = 1.0f;
  for (float& x : *hidden) x = 2.0f;
  for (std::int8_t& x : *cache) x = 3;
  for (float x : *input) ASSERT_EQ(x, 1.0f);
  for (float x : *hidden) ASSERT_EQ(x, 2.0f);
  for (std::int8_t x : *cache) ASSERT_EQ(x, 3);
}

TEST(ArenaLayout, NamesAreCopiedSoTemporaryStringsAreSafe) {
  ArenaLayout layout;
  BufferId ids[20];
  for (int i = 0; i < 20; ++i) {
    const std::string name = "gpt.block" + std::to_string(i) + ".attention_scores";
    ids[i] = layout.add(name.c_str(), 64, 64, i, i + 1);
  }
  ASSERT_TRUE(layout.plan().is_ok());
  EXPECT_STREQ(layout.buffer(ids[13]).name, "gpt.block13.attention_scores");
}

TEST(ArenaLayout, BadBufferIsReportedByPlanWithItsName) {
  ArenaLayout layout;
  layout.add("fine", 16, 16, 0, 1);
  layout.add("rig.output", 16, 16, 5, 2);
  Status status = layout.plan();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(status, "request 1 ('rig.output'): first_use 5")) << status.message();
  EXPECT_FALSE(layout.is_planned());
}

TEST(ArenaLayout, ElementCountThatOverflowsIsReportedByPlan) {
  ArenaLayout layout;
  layout.add_array<double>("huge", SIZE_MAX / 4, 0, 0);
  Status status = layout.plan();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(status, "'huge'")) << status.message();
}

TEST(ArenaLayout, ArenasBeforePlanAreAPreconditionError) {
  StepLayout step;
  EXPECT_EQ(step.layout.allocate_arena().status().code(), StatusCode::kFailedPrecondition);
  alignas(64) static std::uint8_t buffer[4096];
  EXPECT_EQ(step.layout.wrap_arena(buffer, sizeof(buffer)).status().code(),
            StatusCode::kFailedPrecondition);
}

TEST(ArenaLayout, CallerBufferTooSmallIsRejected) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  alignas(64) static std::uint8_t buffer[4096];
  Result<Arena> arena = step.layout.wrap_arena(buffer, 1663);
  EXPECT_EQ(arena.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(arena.status(), "buffer_bytes 1663 is smaller than the 1664 bytes"))
      << arena.status().message();
}

TEST(ArenaLayout, CallerBufferLargeEnoughIsUsedInPlaceWithRoomToSpare) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  alignas(64) static std::uint8_t buffer[4096];
  test_support::AllocationCounter counter;
  Result<Arena> arena = step.layout.wrap_arena(buffer, sizeof(buffer));
  const std::size_t allocations = counter.allocations();
  ASSERT_TRUE(arena.ok()) << arena.status().message();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(arena->base(), buffer);
  EXPECT_EQ(arena->free_bytes(), 4096u - 1664u);
  Result<void*> output = step.layout.pointer(arena.value(), step.output);
  ASSERT_TRUE(output.ok());
  EXPECT_EQ(output.value(), buffer + 1536);
}

TEST(ArenaLayout, PersistentBytesAreAddedToAnOwnedArena) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  Result<Arena> arena = step.layout.allocate_arena(256);
  ASSERT_TRUE(arena.ok());
  EXPECT_EQ(arena->capacity(), 1664u + 256u);
  EXPECT_TRUE(arena->allocate_persistent(256, 64, "session state").ok());
  EXPECT_EQ(arena->allocate_persistent(1, 1, "one more").status().code(),
            StatusCode::kArenaExhausted);
}

TEST(ArenaLayout, SessionsOfOneLayoutHaveIndependentArenas) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  Result<Arena> first = step.layout.allocate_arena();
  Result<Arena> second = step.layout.allocate_arena();
  ASSERT_TRUE(first.ok() && second.ok());
  Result<Span<float>> a = step.layout.span<float>(first.value(), step.hidden);
  Result<Span<float>> b = step.layout.span<float>(second.value(), step.hidden);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->data, b->data);
  (*a)[0] = 1.0f;
  (*b)[0] = 2.0f;
  EXPECT_EQ((*a)[0], 1.0f);
}

TEST(ArenaLayout, SpanOfTheWrongElementSizeOrAnUnknownIdIsRejected) {
  ArenaLayout layout;
  const BufferId bytes = layout.add("three_bytes", 3, 1, 0, 0);
  ASSERT_TRUE(layout.plan().is_ok());
  Result<Arena> arena = layout.allocate_arena();
  ASSERT_TRUE(arena.ok());
  Result<Span<std::uint16_t>> halves = layout.span<std::uint16_t>(arena.value(), bytes);
  EXPECT_EQ(halves.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(halves.status(), "'three_bytes' of 3 bytes")) << halves.status().message();
  EXPECT_EQ(layout.pointer(arena.value(), 7).status().code(), StatusCode::kInvalidArgument);
}

TEST(ArenaLayout, ArenaFromAnotherPlanIsOutOfRangeNotOverrun) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  ArenaLayout small;
  small.add("tiny", 64, 64, 0, 0);
  ASSERT_TRUE(small.plan().is_ok());
  Result<Arena> tiny = small.allocate_arena();
  ASSERT_TRUE(tiny.ok());
  EXPECT_EQ(step.layout.pointer(tiny.value(), step.hidden).status().code(),
            StatusCode::kOutOfRange);
}

TEST(ArenaLayout, AccessorsAfterPlanAllocateNothing) {
  StepLayout step;
  ASSERT_TRUE(step.layout.plan().is_ok());
  Result<Arena> arena = step.layout.allocate_arena();
  ASSERT_TRUE(arena.ok());
  bool all_ok = false;
  EXPECT_NO_HEAP_ALLOCATION({
    Result<Span<float>> input = step.layout.span<float>(arena.value(), step.input);
    Result<Span<float>> output = step.layout.span<float>(arena.value(), step.output);
    Result<void*> cache = step.layout.pointer(arena.value(), step.cache);
    const PlannedBuffer hidden = step.layout.buffer(step.hidden);
    all_ok = input.ok() && output.ok() && cache.ok() && hidden.size == 512 &&
             step.layout.required_bytes() == 1664;
  });
  EXPECT_TRUE(all_ok);
}

}  // namespace
}  // namespace arena
}  // namespace t2mx
