// plan_arena: random problems checked by an independent overlap checker, small cases with exact
// offsets, bad inputs rejected with the request named, and heap-free planning.
#include "runtime/arena/memory_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace t2mx {
namespace arena {
namespace {

// The most bytes live at one step, found by visiting every step (not only first uses, as the
// planner does).
std::size_t brute_force_lower_bound(const std::vector<BufferRequest>& requests) {
  if (requests.empty()) return 0;
  int first = requests[0].first_use;
  int last = requests[0].last_use;
  for (const BufferRequest& r : requests) {
    first = std::min(first, r.first_use);
    last = std::max(last, r.last_use);
  }
  std::size_t best = 0;
  for (int t = first; t <= last; ++t) {
    std::size_t live = 0;
    for (const BufferRequest& r : requests) {
      if (r.first_use <= t && t <= r.last_use) live += r.size;
    }
    best = std::max(best, live);
  }
  return best;
}

// Everything a correct plan must satisfy, written without reference to how the planner works.
::testing::AssertionResult plan_is_valid(const std::vector<BufferRequest>& requests,
                                         const std::vector<std::size_t>& offsets,
                                         const ArenaPlanSummary& summary) {
  std::ostringstream errors;
  std::size_t max_end = 0;
  std::size_t max_alignment = 1;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (offsets[i] % requests[i].alignment != 0) {
      errors << "buffer " << i << " at " << offsets[i] << " is not aligned to "
             << requests[i].alignment << "; ";
    }
    max_end = std::max(max_end, offsets[i] + requests[i].size);
    max_alignment = std::max(max_alignment, requests[i].alignment);
    for (std::size_t j = i + 1; j < requests.size(); ++j) {
      const bool live_together = requests[i].first_use <= requests[j].last_use &&
                                 requests[j].first_use <= requests[i].last_use;
      const bool share_bytes = requests[i].size > 0 && requests[j].size > 0 &&
                               offsets[i] < offsets[j] + requests[j].size &&
                               offsets[j] < offsets[i] + requests[i].size;
      if (live_together && share_bytes) {
        errors << "buffers " << i << " [" << offsets[i] << ", +" << requests[i].size << ") and "
               << j << " [" << offsets[j] << ", +" << requests[j].size << ") overlap; ";
      }
    }
  }
  const std::size_t lower_bound = brute_force_lower_bound(requests);
  if (summary.total_bytes != max_end) {
    errors << "total " << summary.total_bytes << " != largest end " << max_end << "; ";
  }
  if (summary.lower_bound_bytes != lower_bound) {
    errors << "lower bound " << summary.lower_bound_bytes << " != " << lower_bound << "; ";
  }
  if (summary.total_bytes < summary.lower_bound_bytes) errors << "total below lower bound; ";
  if (summary.buffer_count != requests.size()) errors << "buffer_count wrong; ";
  if (summary.max_alignment != max_alignment) errors << "max_alignment wrong; ";
  const double efficiency =
      summary.total_bytes == 0 ? 1.0 : static_cast<double>(lower_bound) / summary.total_bytes;
  if (summary.efficiency != efficiency) errors << "efficiency " << summary.efficiency << "; ";
  const std::string text = errors.str();
  if (text.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text;
}

struct Plan {
  Status status;
  std::vector<std::size_t> offsets;
  ArenaPlanSummary summary;
};

Plan plan(const std::vector<BufferRequest>& requests) {
  Plan p;
  p.offsets.assign(requests.size(), SIZE_MAX);
  p.status = plan_arena(requests.data(), requests.size(), p.offsets.data(), &p.summary);
  return p;
}

BufferRequest request(std::size_t size, int first_use, int last_use, std::size_t alignment = 1,
                      const char* name = nullptr) {
  BufferRequest r;
  r.size = size;
  r.alignment = alignment;
  r.first_use = first_use;
  r.last_use = last_use;
  r.name = name;
  return r;
}

TEST(MemoryPlanner, RandomProblemsGiveValidPlans) {
  std::mt19937 rng(20261212);
  double worst_efficiency = 1.0;
  double efficiency_sum = 0.0;
  int planned_problems = 0;
  for (int problem = 0; problem < 400; ++problem) {
    const int count = std::uniform_int_distribution<int>(0, 40)(rng);
    const int steps = std::uniform_int_distribution<int>(1, 30)(rng);
    std::vector<BufferRequest> requests;
    for (int i = 0; i < count; ++i) {
      int a = std::uniform_int_distribution<int>(0, steps - 1)(rng);
      int b = std::uniform_int_distribution<int>(0, steps - 1)(rng);
      if (a > b) std::swap(a, b);
      // Some zero-sized buffers, some tiny, some large; alignments 1..256.
      std::size_t size = std::uniform_int_distribution<std::size_t>(0, 5000)(rng);
      if (size < 100) size = size % 3;
      const std::size_t alignment = std::size_t{1} << std::uniform_int_distribution<int>(0, 8)(rng);
      requests.push_back(request(size, a, b, alignment));
    }
    const Plan p = plan(requests);
    ASSERT_TRUE(p.status.is_ok()) << "problem " << problem << ": " << p.status.message();
    ASSERT_TRUE(plan_is_valid(requests, p.offsets, p.summary)) << "problem " << problem;
    worst_efficiency = std::min(worst_efficiency, p.summary.efficiency);
    if (count > 0) {
      efficiency_sum += p.summary.efficiency;
      ++planned_problems;
    }
  }
  // Visible in --gtest_output=xml: how close greedy-by-size comes to the lower bound.
  RecordProperty("worst_efficiency", std::to_string(worst_efficiency));
  RecordProperty("mean_efficiency", std::to_string(efficiency_sum / planned_problems));
  // Greedy by size is a heuristic, but close to the bound on random lifetimes (seen: worst 0.80,
  // mean 0.97); a planner that stopped reusing memory would fall far below these.
  EXPECT_GT(worst_efficiency, 0.7);
  EXPECT_GT(efficiency_sum / planned_problems, 0.9);
}

TEST(MemoryPlanner, PlansAreDeterministic) {
  std::mt19937 rng(7);
  std::vector<BufferRequest> requests;
  for (int i = 0; i < 30; ++i) {
    const int a = std::uniform_int_distribution<int>(0, 9)(rng);
    requests.push_back(request(std::uniform_int_distribution<std::size_t>(1, 64)(rng) * 16, a,
                               a + std::uniform_int_distribution<int>(0, 4)(rng), 16));
  }
  const Plan first = plan(requests);
  const Plan second = plan(requests);
  ASSERT_TRUE(first.status.is_ok());
  EXPECT_EQ(first.offsets, second.offsets);
}

TEST(MemoryPlanner, BuffersWithDisjointLifetimesShareOffsetZero) {
  const std::vector<BufferRequest> requests = {request(100, 0, 0), request(300, 1, 1),
                                               request(200, 2, 2)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.offsets, (std::vector<std::size_t>{0, 0, 0}));
  EXPECT_EQ(p.summary.total_bytes, 300u);
  EXPECT_EQ(p.summary.lower_bound_bytes, 300u);
  EXPECT_DOUBLE_EQ(p.summary.efficiency, 1.0);
}

TEST(MemoryPlanner, ChainOfOverlapsIsPackedOptimally) {
  // a and c never meet, so both sit at 0 and b goes above them.
  const std::vector<BufferRequest> requests = {request(100, 0, 1), request(50, 1, 2),
                                               request(100, 2, 3)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.offsets, (std::vector<std::size_t>{0, 100, 0}));
  EXPECT_EQ(p.summary.total_bytes, 150u);
  EXPECT_EQ(p.summary.lower_bound_bytes, 150u);
}

TEST(MemoryPlanner, SmallBufferFillsTheGapBelowALargerOne) {
  // x and y overlap (y goes to 100); z meets only y, so it takes the free bytes at 0.
  const std::vector<BufferRequest> requests = {request(100, 0, 0), request(100, 0, 1),
                                               request(50, 1, 1)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.offsets, (std::vector<std::size_t>{0, 100, 0}));
  EXPECT_EQ(p.summary.total_bytes, 200u);
}

TEST(MemoryPlanner, LargestBuffersArePlacedFirst) {
  // Sorted: a(100), b(80), c(70), d(20). b and c both sit just above a; d meets only a.
  const std::vector<BufferRequest> requests = {request(20, 1, 1), request(100, 0, 2),
                                               request(80, 0, 0), request(70, 2, 2)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.offsets, (std::vector<std::size_t>{100, 0, 100, 100}));
  EXPECT_EQ(p.summary.total_bytes, 180u);
  EXPECT_EQ(p.summary.lower_bound_bytes, 180u);
}

TEST(MemoryPlanner, AlignmentPushesABufferToItsNextMultiple) {
  const std::vector<BufferRequest> requests = {request(10, 0, 0, 1), request(10, 0, 0, 64)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.offsets, (std::vector<std::size_t>{0, 64}));
  EXPECT_EQ(p.summary.total_bytes, 74u);
  EXPECT_EQ(p.summary.lower_bound_bytes, 20u);
  EXPECT_EQ(p.summary.max_alignment, 64u);
  EXPECT_DOUBLE_EQ(p.summary.efficiency, 20.0 / 74.0);
}

TEST(MemoryPlanner, ZeroSizedBuffersTakeNoRoom) {
  const std::vector<BufferRequest> requests = {request(0, 0, 5), request(40, 0, 5),
                                               request(0, 2, 3, 16)};
  const Plan p = plan(requests);
  ASSERT_TRUE(p.status.is_ok());
  EXPECT_EQ(p.summary.total_bytes, 40u);
  EXPECT_EQ(p.offsets[1], 0u);
  EXPECT_TRUE(plan_is_valid(requests, p.offsets, p.summary));
}

TEST(MemoryPlanner, EmptyPlanIsZeroBytesAndFullyEfficient) {
  ArenaPlanSummary summary;
  summary.total_bytes = 99;
  ASSERT_TRUE(plan_arena(nullptr, 0, nullptr, &summary).is_ok());
  EXPECT_EQ(summary.total_bytes, 0u);
  EXPECT_EQ(summary.lower_bound_bytes, 0u);
  EXPECT_EQ(summary.buffer_count, 0u);
  EXPECT_DOUBLE_EQ(summary.efficiency, 1.0);
}

TEST(MemoryPlanner, AlignmentThatIsNotAPowerOfTwoIsRejectedWithTheRequestNamed) {
  const std::vector<BufferRequest> requests = {request(8, 0, 0, 8, "ok"),
                                               request(8, 0, 0, 24, "gpt.block3.qkv")};
  const Plan p = plan(requests);
  EXPECT_EQ(p.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(p.status.message()).find("request 1 ('gpt.block3.qkv')"), std::string::npos)
      << p.status.message();
  EXPECT_NE(std::string(p.status.message()).find("alignment 24"), std::string::npos);
}

TEST(MemoryPlanner, ZeroAndOversizedAlignmentsAreRejected) {
  const std::vector<BufferRequest> zero = {request(8, 0, 0, 0, "zero")};
  EXPECT_EQ(plan(zero).status.code(), StatusCode::kInvalidArgument);
  const std::vector<BufferRequest> huge = {request(8, 0, 0, kMaxRequestAlignment * 2, "huge")};
  const Plan p = plan(huge);
  EXPECT_EQ(p.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(p.status.message()).find("'huge'"), std::string::npos);
}

TEST(MemoryPlanner, FirstUseAfterLastUseIsRejectedWithTheFieldNamed) {
  const std::vector<BufferRequest> requests = {request(8, 4, 2, 1, "decoder.ring")};
  const Plan p = plan(requests);
  EXPECT_EQ(p.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(p.status.message()).find("'decoder.ring'"), std::string::npos);
  EXPECT_NE(std::string(p.status.message()).find("first_use 4 is after last_use 2"),
            std::string::npos)
      << p.status.message();
}

TEST(MemoryPlanner, SizeThatOverflowsWithItsAlignmentIsRejected) {
  const std::vector<BufferRequest> requests = {request(SIZE_MAX - 3, 0, 0, 64, "kv_cache")};
  const Plan p = plan(requests);
  EXPECT_EQ(p.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(p.status.message()).find("('kv_cache'): size"), std::string::npos)
      << p.status.message();
}

TEST(MemoryPlanner, BuffersWhoseSumOverflowsAreRejectedNotWrapped) {
  const std::size_t half = SIZE_MAX / 2 + 1;
  const std::vector<BufferRequest> requests = {request(half, 0, 1, 1, "first"),
                                               request(half, 1, 2, 1, "second")};
  const Plan p = plan(requests);
  EXPECT_EQ(p.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(p.status.message()).find("'second'"), std::string::npos)
      << p.status.message();
}

TEST(MemoryPlanner, NullArraysAreRejectedByName) {
  std::size_t offset = 0;
  const BufferRequest r = request(8, 0, 0);
  Status no_requests = plan_arena(nullptr, 1, &offset, nullptr);
  EXPECT_EQ(no_requests.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(no_requests.message()).find("requests"), std::string::npos);
  Status no_offsets = plan_arena(&r, 1, nullptr, nullptr);
  EXPECT_EQ(no_offsets.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(no_offsets.message()).find("offsets_out"), std::string::npos);
}

TEST(MemoryPlanner, PlanningInCallerScratchTouchesNoHeapAndMatchesPlanArena) {
  std::vector<BufferRequest> requests;
  for (int i = 0; i < 20; ++i) {
    requests.push_back(request(static_cast<std::size_t>(64 * (i % 7 + 1)), i % 5, i % 5 + 3, 64));
  }
  std::vector<std::size_t> scratch(plan_arena_scratch_bytes(requests.size()) / sizeof(std::size_t));
  std::vector<std::size_t> offsets(requests.size());
  ArenaPlanSummary summary;
  Status status;
  EXPECT_NO_HEAP_ALLOCATION(
      status = plan_arena_with_scratch(requests.data(), requests.size(), offsets.data(), &summary,
                                       scratch.data(), scratch.size() * sizeof(std::size_t)));
  ASSERT_TRUE(status.is_ok()) << status.message();
  const Plan reference = plan(requests);
  EXPECT_EQ(offsets, reference.offsets);
  EXPECT_EQ(summary.total_bytes, reference.summary.total_bytes);
  EXPECT_TRUE(plan_is_valid(requests, offsets, summary));
}

TEST(MemoryPlanner, TooSmallScratchIsRejectedByName) {
  const std::vector<BufferRequest> requests = {request(8, 0, 0), request(8, 0, 0)};
  std::size_t scratch[3];
  std::size_t offsets[2];
  Status status =
      plan_arena_with_scratch(requests.data(), 2, offsets, nullptr, scratch, sizeof(scratch));
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(status.message()).find("scratch must be 32 bytes"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace arena
}  // namespace t2mx
