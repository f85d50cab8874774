// AllocationCounter and the per-thread counts the allocator hooks feed.
#include "tests/support/allocation_counter.h"

#include <atomic>

#include "tests/support/heap_hooks.h"

namespace t2mx {
namespace test_support {
namespace {

// Plain data with constant initialisation and initial-exec TLS: reading or bumping it from
// inside malloc can never call malloc (no lazy TLS allocation, no constructor).
__attribute__((tls_model("initial-exec"))) thread_local HeapCount this_thread_count;

// Every thread's allocations together (lock-free atomics: safe inside malloc).
std::atomic<std::size_t> all_allocations{0}, all_bytes{0}, all_deallocations{0};

HeapCount all_threads_count() {
  HeapCount c;
  c.allocations = all_allocations.load(std::memory_order_acquire);
  c.bytes = all_bytes.load(std::memory_order_acquire);
  c.deallocations = all_deallocations.load(std::memory_order_acquire);
  return c;
}

}  // namespace

namespace detail {

void record_allocation(std::size_t bytes) {
  ++this_thread_count.allocations;
  this_thread_count.bytes += bytes;
  all_allocations.fetch_add(1, std::memory_order_relaxed);
  all_bytes.fetch_add(bytes, std::memory_order_relaxed);
}

void record_deallocation() {
  ++this_thread_count.deallocations;
  all_deallocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace detail

AllocationCounter::AllocationCounter(CountScope scope) : scope_(scope) {
  detail::install_heap_hooks();
  start_ = scope_ == CountScope::kAllThreads ? all_threads_count() : this_thread_count;
}

HeapCount AllocationCounter::count() const {
  const HeapCount now = scope_ == CountScope::kAllThreads ? all_threads_count() : this_thread_count;
  HeapCount delta;
  delta.allocations = now.allocations - start_.allocations;
  delta.bytes = now.bytes - start_.bytes;
  delta.deallocations = now.deallocations - start_.deallocations;
  return delta;
}

}  // namespace test_support
}  // namespace t2mx
