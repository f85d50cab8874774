// Allocation hooks for ASan/TSan builds: the sanitizer runtime owns malloc and operator new, and
// calls these hooks from its allocator for every allocation and free (new, malloc, calloc,
// realloc, strdup, ...), on the allocating thread.
#include "tests/support/heap_hooks.h"

#if T2MX_HEAP_HOOKS_FROM_SANITIZER

#include <cstdio>
#include <cstdlib>

// Declared here because GCC does not ship <sanitizer/allocator_interface.h>; the signature is
// the sanitizer runtime's public interface (returns nonzero on success).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* pointer, std::size_t size),
    void (*free_hook)(const volatile void* pointer));

namespace t2mx {
namespace test_support {
namespace detail {
namespace {

void on_malloc(const volatile void*, std::size_t size) {
  record_allocation(size);
}
void on_free(const volatile void*) {
  record_deallocation();
}

}  // namespace

void install_heap_hooks() {
  static const int installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
  if (installed == 0) {
    // Without hooks every count would read 0 and "no allocation" tests would pass vacuously.
    std::fprintf(stderr, "t2mx_test_support: the sanitizer refused allocation hooks\n");
    std::abort();
  }
}

}  // namespace detail
}  // namespace test_support
}  // namespace t2mx

#endif  // T2MX_HEAP_HOOKS_FROM_SANITIZER
