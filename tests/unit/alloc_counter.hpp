#pragma once
// Heap-allocation counter shared by the tests of the cpwalk_unit_tests executable.
//
// Global malloc/calloc/realloc/operator new can be replaced only once per executable, and
// tests/unit/test_qp_alloc.cpp already does it (with a counter private to that file). That file
// is the one place that defines the replacements; it exports its counter through
//
//   extern "C" long cpwalk_test_allocation_count() { return g_allocations.load(); }
//
// and every other test reads it through this header. The declaration is weak so that the
// executable links whether or not the replacing file exports it; allocation_counter_available()
// tells whether it does (a test that needs it must fail, not skip, when it does not).

extern "C" long cpwalk_test_allocation_count() __attribute__((weak));

inline bool allocation_counter_available() { return &cpwalk_test_allocation_count != nullptr; }

inline long allocation_count() {
  return allocation_counter_available() ? cpwalk_test_allocation_count() : -1;
}
