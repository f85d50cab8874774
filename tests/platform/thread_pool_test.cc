// platform::ThreadPool: every item runs exactly once, on several threads, and every
// parallel region is counted (the benchmark reports dispatches per product from it).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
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

TEST(ThreadPool, OddCountsAndTilesAreCoveredExactlyOnceOnOneAndThreeThreads) {
  for (int threads : {1, 3}) {
    ThreadPool pool(threads);
    std::uint64_t calls = 0;
    for (std::size_t count : {1u, 2u, 5u, 13u, 97u}) {
      for (std::size_t tile : {0u, 1u, 3u, 7u, 200u}) {
        SCOPED_TRACE(::testing::Message()
                     << threads << " threads, count " << count << ", tile " << tile);
        std::vector<std::atomic<int>> hits(count);
        std::atomic<int> bad_ranges{0};
        pool.parallel_for(count, tile, [&](std::size_t begin, std::size_t end) {
          if (begin >= end || end > count) bad_ranges.fetch_add(1);
          for (std::size_t i = begin; i < end && i < count; ++i) hits[i].fetch_add(1);
        });
        ++calls;
        EXPECT_EQ(bad_ranges.load(), 0);
        for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << "item " << i;
        EXPECT_EQ(pool.dispatch_count(), calls);
      }
    }
    // An empty range runs nothing and is not a dispatch.
    pool.parallel_for(0, 4, [&](std::size_t, std::size_t) { ADD_FAILURE(); });
    EXPECT_EQ(pool.dispatch_count(), calls);
  }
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
