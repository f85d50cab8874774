// Proves AllocationCounter sees every kind of heap allocation made on its thread, and nothing
// else: the later "a session step allocates nothing" tests are only as good as this.
#include "tests/support/allocation_counter.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <malloc.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace t2mx {
namespace test_support {
namespace {

// Keeps the compiler from proving an allocation unused and deleting it (GCC removes unused
// new/delete and malloc/free pairs).
void escape(const void* pointer) {
  asm volatile("" : : "g"(pointer) : "memory");
}

TEST(AllocationCounter, VectorPushBackIsCounted) {
  std::vector<int> values;
  AllocationCounter counter;
  values.push_back(7);
  escape(values.data());
  const HeapCount count = counter.count();
  EXPECT_EQ(count.allocations, 1u);
  EXPECT_GE(count.bytes, sizeof(int));
}

TEST(AllocationCounter, StrdupIsCounted) {
  AllocationCounter counter;
  char* copy = strdup("a string the C library copies with its own malloc");
  escape(copy);
  const HeapCount after_strdup = counter.count();
  std::free(copy);
  const HeapCount after_free = counter.count();
  EXPECT_EQ(after_strdup.allocations, 1u);
  EXPECT_GE(after_strdup.bytes, std::strlen("a string the C library copies with its own malloc"));
  EXPECT_EQ(after_free.deallocations, 1u);
}

TEST(AllocationCounter, StackWorkIsNotCounted) {
  AllocationCounter counter;
  std::array<int, 256> values{};
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<int>(i * i);
  char text[64];
  std::snprintf(text, sizeof(text), "%d %s", values[17], "no heap");
  escape(values.data());
  escape(text);
  const HeapCount count = counter.count();
  EXPECT_EQ(count.allocations, 0u);
  EXPECT_EQ(count.bytes, 0u);
  EXPECT_EQ(count.deallocations, 0u);
}

TEST(AllocationCounter, EveryOperatorNewFormIsCounted) {
  AllocationCounter counter;
  int* one = new int(1);
  escape(one);
  int* many = new int[10];
  escape(many);
  int* nothrow_one = new (std::nothrow) int(2);
  escape(nothrow_one);
  int* nothrow_many = new (std::nothrow) int[3];
  escape(nothrow_many);
  struct alignas(128) CacheLines {
    char bytes[256];
  };
  CacheLines* aligned = new CacheLines;
  escape(aligned);
  CacheLines* aligned_many = new CacheLines[2];
  escape(aligned_many);
  CacheLines* aligned_nothrow = new (std::nothrow) CacheLines;
  escape(aligned_nothrow);
  void* raw = ::operator new(100);
  escape(raw);
  const HeapCount count = counter.count();
  delete one;
  delete[] many;
  delete nothrow_one;
  delete[] nothrow_many;
  delete aligned;
  delete[] aligned_many;
  delete aligned_nothrow;
  ::operator delete(raw);
  EXPECT_EQ(count.allocations, 8u);
  EXPECT_GE(count.bytes, sizeof(int) * (1 + 10 + 1 + 3) + 256 * 4 + 100);
  EXPECT_EQ(counter.deallocations(), 8u);
}

TEST(AllocationCounter, EveryCAllocatorIsCounted) {
  AllocationCounter counter;
  void* a = std::malloc(10);
  escape(a);
  void* b = std::calloc(4, 8);
  escape(b);
  a = std::realloc(a, 1000);
  escape(a);
  void* c = nullptr;
  ASSERT_EQ(posix_memalign(&c, 64, 48), 0);
  escape(c);
  void* d = aligned_alloc(64, 128);
  escape(d);
  void* e = memalign(32, 16);
  escape(e);
  const HeapCount count = counter.count();
  const std::uintptr_t c_address = reinterpret_cast<std::uintptr_t>(c);
  const std::uintptr_t d_address = reinterpret_cast<std::uintptr_t>(d);
  std::free(a);
  std::free(b);
  std::free(c);
  std::free(d);
  std::free(e);
  EXPECT_EQ(count.allocations, 6u);
  EXPECT_GE(count.bytes, 10u + 32u + 1000u + 48u + 128u + 16u);
  EXPECT_EQ(c_address % 64, 0u);
  EXPECT_EQ(d_address % 64, 0u);
}

TEST(AllocationCounter, StringAndContainerGrowthAreCounted) {
  AllocationCounter counter;
  std::string text(100, 'x');  // past the small-string buffer
  escape(text.data());
  std::vector<double> values(50);
  escape(values.data());
  EXPECT_EQ(counter.allocations(), 2u);
}

TEST(AllocationCounter, AllocationsInsideTheCxxRuntimeLibraryAreCounted) {
  AllocationCounter counter;
  // libstdc++ builds the exception's message string inside its own shared library.
  const std::runtime_error error("a message long enough to need the heap");
  escape(error.what());
  EXPECT_GE(counter.allocations(), 1u);
}

TEST(AllocationCounter, OtherThreadsAllocationsAreNotCounted) {
  std::atomic<int> stage{0};
  std::thread worker([&stage] {
    while (stage.load() != 1) {
    }
    for (int i = 0; i < 20; ++i) {
      void* p = std::malloc(64);
      escape(p);
      std::free(p);
    }
    stage.store(2);
  });
  std::size_t allocations = 0;
  {
    AllocationCounter counter;
    stage.store(1);
    while (stage.load() != 2) {
    }
    allocations = counter.allocations();
  }
  worker.join();
  EXPECT_EQ(allocations, 0u);
}

TEST(AllocationCounter, AllThreadsScopeCountsAWorkersAllocations) {
  std::atomic<int> stage{0};
  std::thread worker([&stage] {
    while (stage.load() != 1) {
    }
    for (int i = 0; i < 20; ++i) {
      void* p = std::malloc(64);
      escape(p);
      std::free(p);
    }
    stage.store(2);
  });
  HeapCount seen;
  {
    AllocationCounter counter(CountScope::kAllThreads);
    stage.store(1);
    while (stage.load() != 2) {
    }
    seen = counter.count();
  }
  worker.join();
  EXPECT_GE(seen.allocations, 20u);
  EXPECT_GE(seen.bytes, 20u * 64);
  EXPECT_GE(seen.deallocations, 20u);
}

TEST(AllocationCounter, NestedCountersEachSeeTheirOwnScope) {
  AllocationCounter outer;
  void* first = std::malloc(8);
  escape(first);
  std::size_t inner_allocations = 0;
  {
    AllocationCounter inner;
    void* second = std::malloc(8);
    escape(second);
    inner_allocations = inner.allocations();
    std::free(second);
  }
  const std::size_t outer_allocations = outer.allocations();
  std::free(first);
  EXPECT_EQ(inner_allocations, 1u);
  EXPECT_EQ(outer_allocations, 2u);
}

TEST(AllocationCounter, NoHeapAllocationMacroPassesForStackWork) {
  int sum = 0;
  EXPECT_NO_HEAP_ALLOCATION(for (int i = 0; i < 10; ++i) sum += i);
  EXPECT_EQ(sum, 45);
}

// The macro must fail, and say so, when the statement allocates.
void allocate_inside_the_macro() {
  EXPECT_NO_HEAP_ALLOCATION({
    std::vector<int> values(3);
    escape(values.data());
  });
}

TEST(AllocationCounter, NoHeapAllocationMacroFailsWhenTheStatementAllocates) {
  EXPECT_NONFATAL_FAILURE(allocate_inside_the_macro(), "made 1 heap allocation(s)");
}

}  // namespace
}  // namespace test_support
}  // namespace t2mx
