// Replaces the global scalar operator new/delete with counting malloc/free (see
// allocation_counter.h). The array forms are left alone: libstdc++'s call the scalar ones,
// and under AddressSanitizer its own array forms must stay paired with each other.
#include "tests/rig/allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace t2mx::rig::testing {

long heap_allocations() {
  return g_allocations.load();
}

}  // namespace t2mx::rig::testing
