// AllocationCounter: counts the heap allocations this thread makes while a counter is in scope,
// for tests that prove a hot path (a session step, an arena accessor) never touches the heap.
//
// Every allocation is seen at the allocator, so nothing slips past: operator new / new[] in all
// their forms (plain, nothrow, aligned) reach malloc or aligned_alloc in libstdc++, and malloc,
// calloc, realloc, reallocarray, posix_memalign, aligned_alloc, memalign, valloc, pvalloc and
// the C library's own callers (strdup, ...) are counted where they land:
//   - normal builds (glibc, x86-64 or aarch64): this library defines the malloc family and
//     forwards to glibc's __libc_malloc & co. (heap_interposer_glibc.cc);
//   - ASan / TSan builds, whose runtime already owns malloc: the sanitizer's allocator hooks
//     (heap_hooks_sanitizer.cc).
// By default counts are per thread, so other threads' allocations never show, and a counter
// must be read on the thread that made it. CountScope::kAllThreads counts every thread of the
// process instead (worker threads of a pool included), for code that runs on several threads;
// such a counter sees whatever any other thread allocates meanwhile, so the test must keep the
// process quiet. Counters nest: each sees everything since its own construction.
// Linking t2mx_test_support changes nothing for a test binary that never makes a counter.
#pragma once

#include <cstddef>

#include <gtest/gtest.h>

namespace t2mx {
namespace test_support {

struct HeapCount {
  std::size_t allocations = 0;    // calls that returned (or tried to return) new memory
  std::size_t bytes = 0;          // bytes those calls asked for
  std::size_t deallocations = 0;  // frees of non-null pointers
};

enum class CountScope { kThisThread, kAllThreads };

class AllocationCounter {
 public:
  // Starts counting this thread's (or every thread's) allocations now.
  explicit AllocationCounter(CountScope scope = CountScope::kThisThread);
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // What this thread allocated since construction. Reading allocates nothing.
  HeapCount count() const;
  std::size_t allocations() const { return count().allocations; }
  std::size_t bytes() const { return count().bytes; }
  std::size_t deallocations() const { return count().deallocations; }

 private:
  CountScope scope_;
  HeapCount start_;
};

}  // namespace test_support
}  // namespace t2mx

// Runs the statement(s) and fails the test (non-fatally) if they made any heap allocation on
// this thread, saying how many and how many bytes. The statements run in their own block:
// assign results to variables declared before the macro to check them afterwards.
#define EXPECT_NO_HEAP_ALLOCATION(...) \
  T2MX_NO_HEAP_ALLOCATION_IMPL_(EXPECT_EQ, kThisThread, __VA_ARGS__)
// As EXPECT_NO_HEAP_ALLOCATION, but returns from the test on failure.
#define ASSERT_NO_HEAP_ALLOCATION(...) \
  T2MX_NO_HEAP_ALLOCATION_IMPL_(ASSERT_EQ, kThisThread, __VA_ARGS__)
// As EXPECT_NO_HEAP_ALLOCATION, counting every thread of the process (a thread pool's workers).
#define EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD(...) \
  T2MX_NO_HEAP_ALLOCATION_IMPL_(EXPECT_EQ, kAllThreads, __VA_ARGS__)

#define T2MX_NO_HEAP_ALLOCATION_IMPL_(check, scope, ...)                                           \
  do {                                                                                             \
    const ::t2mx::test_support::AllocationCounter t2mx_heap_counter_(                              \
        ::t2mx::test_support::CountScope::scope);                                                  \
    __VA_ARGS__;                                                                                   \
    /* Read before gtest's own machinery can allocate. */                                          \
    const ::t2mx::test_support::HeapCount t2mx_heap_count_ = t2mx_heap_counter_.count();           \
    check(t2mx_heap_count_.allocations, 0u)                                                        \
        << "`" #__VA_ARGS__ "` made " << t2mx_heap_count_.allocations << " heap allocation(s) of " \
        << t2mx_heap_count_.bytes << " bytes in all";                                              \
  } while (0)
