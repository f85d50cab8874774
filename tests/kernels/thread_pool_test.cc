// platform::ThreadPool: every item runs exactly once, on several threads, and every
// parallel region is counted (the benchmark reports dispatches per product from it).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <vector>

#include "platform/thread_pool.h"

namespace t2mx::platform {
namespace {

TEST(ThreadPool, ParallelForCoversEveryItemOnceAndCountsOneDispatch) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.num_threads(), 3);
  std::vector<std::atomic<int>> hits(1001);
  pool.parallel_for(hits.size(), 7, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) hits[i].fetch_add(1);
  });
  for (auto& h : hits) ASSERT_EQ(h.load(), 1);
  EXPECT_EQ(pool.dispatch_count(), 1u);
}

TEST(ThreadPool, PerThreadSplitGivesOneContiguousRangePerThread) {
  ThreadPool pool(2);
  std::atomic<int> ranges{0};
  std::atomic<std::size_t> covered{0};
  pool.parallel_for_per_thread(128, 1, [&](std::size_t begin, std::size_t end) {
    ranges.fetch_add(1);
    covered.fetch_add(end - begin);
  });
  EXPECT_EQ(ranges.load(), 2);
  EXPECT_EQ(covered.load(), 128u);
}

TEST(ThreadPool, SingleThreadPoolRunsInlineAndStillCounts) {
  ThreadPool pool(1);
  EXPECT_EQ(pool.num_threads(), 1);
  EXPECT_EQ(pool.pthreadpool(), nullptr);
  std::size_t sum = 0;  // no atomics needed: everything runs on this thread
  pool.parallel_for(10, 3, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) sum += i;
  });
  pool.note_external_dispatch();
  EXPECT_EQ(sum, 45u);
  EXPECT_EQ(pool.dispatch_count(), 2u);
}

}  // namespace
}  // namespace t2mx::platform
