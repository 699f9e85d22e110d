# Sanitizer build (CPWALK_SANITIZE, the second pass of scripts/test.sh): the test executables
# that count heap allocations link tests/common/counting_allocator.cpp, which replaces malloc and
# operator new and cannot coexist with AddressSanitizer's allocator. Swap it for a version that
# counts through the sanitizer allocator's hooks, so that the "no heap in the cycle" tests still
# run (and assert) under ASan.
if(CPWALK_SANITIZE)
  foreach(target IN ITEMS cpwalk_unit_tests cpwalk_alloc_tests)
    if(TARGET ${target})
      get_target_property(sources ${target} SOURCES)
      list(TRANSFORM sources REPLACE "common/counting_allocator\\.cpp$"
           "${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_counting_allocator.cpp")
      set_property(TARGET ${target} PROPERTY SOURCES ${sources})
    endif()
  endforeach()
endif()
