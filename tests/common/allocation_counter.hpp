#pragma once
// Heap allocations so far in this process, counted by tests/common/counting_allocator.cpp (linked
// into every test executable that includes this header).

extern "C" long cpwalk_test_allocation_count();

inline long allocation_count() { return cpwalk_test_allocation_count(); }
