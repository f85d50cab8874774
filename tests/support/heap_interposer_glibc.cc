// Allocation hooks for normal glibc builds (x86-64 and aarch64): this file defines the malloc
// family in the test executable, which glibc supports ("Replacing malloc" in its manual): the
// dynamic linker binds every caller — libstdc++'s operator new, the C library's strdup and
// friends — to these definitions, and each counts and forwards to glibc's own allocator through
// its __libc_* entry points. Everything therefore still comes from, and returns to, one heap.
#include "tests/support/heap_hooks.h"

#if !T2MX_HEAP_HOOKS_FROM_SANITIZER

#if !defined(__GLIBC__)
#error "t2mx_test_support counts allocations by interposing glibc's malloc (or sanitizer hooks)"
#endif

#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>

extern "C" {
// glibc's allocator, exported under these names for exactly this use.
void* __libc_malloc(std::size_t size);
void __libc_free(void* pointer);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
}

namespace t2mx {
namespace test_support {
namespace detail {

// Nothing to install: the definitions below are live from the start of the process.
void install_heap_hooks() {}

}  // namespace detail
}  // namespace test_support
}  // namespace t2mx

namespace {

using t2mx::test_support::detail::record_allocation;
using t2mx::test_support::detail::record_deallocation;

bool is_power_of_two(std::size_t x) {
  return x != 0 && (x & (x - 1)) == 0;
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  record_allocation(size);
  return __libc_malloc(size);
}

void free(void* pointer) noexcept {
  if (pointer != nullptr) record_deallocation();
  __libc_free(pointer);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  record_allocation(__builtin_mul_overflow(count, size, &bytes) ? SIZE_MAX : bytes);
  return __libc_calloc(count, size);
}

void* realloc(void* pointer, std::size_t size) noexcept {
  // glibc's realloc(p, 0) frees p; anything else may move the block, i.e. allocates.
  if (pointer != nullptr && size == 0) {
    record_deallocation();
  } else {
    record_allocation(size);
  }
  return __libc_realloc(pointer, size);
}

void* reallocarray(void* pointer, std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(pointer, bytes);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  record_allocation(size);
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  record_allocation(size);
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (!is_power_of_two(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  record_allocation(size);
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}

void* valloc(std::size_t size) noexcept {
  record_allocation(size);
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  record_allocation(size);
  return __libc_pvalloc(size);
}

}  // extern "C"

#endif  // !T2MX_HEAP_HOOKS_FROM_SANITIZER
