// AllocationCounter and the per-thread counts the allocator hooks feed.
#include "tests/support/allocation_counter.h"

#include "tests/support/heap_hooks.h"

namespace t2mx {
namespace test_support {
namespace {

// Plain data with constant initialisation and initial-exec TLS: reading or bumping it from
// inside malloc can never call malloc (no lazy TLS allocation, no constructor).
__attribute__((tls_model("initial-exec"))) thread_local HeapCount this_thread_count;

}  // namespace

namespace detail {

void record_allocation(std::size_t bytes) {
  ++this_thread_count.allocations;
  this_thread_count.bytes += bytes;
}

void record_deallocation() {
  ++this_thread_count.deallocations;
}

}  // namespace detail

AllocationCounter::AllocationCounter() {
  detail::install_heap_hooks();
  start_ = this_thread_count;
}

HeapCount AllocationCounter::count() const {
  const HeapCount now = this_thread_count;
  HeapCount delta;
  delta.allocations = now.allocations - start_.allocations;
  delta.bytes = now.bytes - start_.bytes;
  delta.deallocations = now.deallocations - start_.deallocations;
  return delta;
}

}  // namespace test_support
}  // namespace t2mx
