// Allocation counting for the sanitizer build (CPWALK_SANITIZE): replaces
// tests/common/counting_allocator.cpp, whose malloc/operator new replacements call glibc's
// allocator directly and so cannot coexist with AddressSanitizer's (memory from __libc_malloc
// freed through ASan's free: the test executables crash before main). Here the count comes from
// the sanitizer allocator's own hook, called on every allocation (malloc, calloc, realloc,
// operator new, aligned forms), so tests/common/allocation_counter.hpp reads the same thing.

#include <atomic>
#include <cstddef>

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {

std::atomic<long> g_allocations{0};

void on_malloc(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void on_free(const volatile void*) {}

// Installed before main (and before any test runs).
const int g_installed = __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);

}  // namespace

extern "C" long cpwalk_test_allocation_count() {
  (void)g_installed;
  return g_allocations.load();
}
