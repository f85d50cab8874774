// The seam between AllocationCounter and whichever allocator hook this build uses (glibc
// interposition or sanitizer hooks). Internal to t2mx_test_support.
#pragma once

#include <cstddef>

// Sanitizers that own malloc themselves: interposing it beside them would break them, so those
// builds use the sanitizer's allocator hooks instead.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define T2MX_HEAP_HOOKS_FROM_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define T2MX_HEAP_HOOKS_FROM_SANITIZER 1
#endif
#endif
#ifndef T2MX_HEAP_HOOKS_FROM_SANITIZER
#define T2MX_HEAP_HOOKS_FROM_SANITIZER 0
#endif

namespace t2mx {
namespace test_support {
namespace detail {

// Called by the hooks, on the allocating thread; they touch only thread-local counters.
void record_allocation(std::size_t bytes);
void record_deallocation();
// Makes sure the hooks are live (defined by the active hook backend; also what pulls that
// backend's object file out of the static library). Idempotent.
void install_heap_hooks();

}  // namespace detail
}  // namespace test_support
}  // namespace t2mx
