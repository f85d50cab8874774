# Test suites: one GoogleTest executable per component folder (tests/<component>/), and
# benchmarks under tests/benchmarks/. Runtime suites are built in every configuration,
# including aarch64 (run through qemu-aarch64, the crosscompiling emulator); host-tool suites
# only when T2MX_RUNTIME_ONLY is off, and suites that need LibTorch only with T2MX_WITH_TORCH.
include(GoogleTest)

# t2mx_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [HOST_ONLY] [TORCH] [WRITES_FILES]
#               [ISA_VARIANTS])
# HOST_ONLY: the suite tests host tools (converter, training) and is skipped in runtime-only builds.
# TORCH: the suite needs LibTorch (links it, or runs t2mx-train); skipped without T2MX_WITH_TORCH
# (which runtime-only builds imply).
# WRITES_FILES: the suite writes files (always through tests/support/scratch_files.h); labelled
# `writes_files` so scripts/test-all.sh can repeat these suites in parallel to catch two test
# processes sharing a path.
# ISA_VARIANTS: the suite runs once more per lower instruction-set level this architecture's
# dispatcher has, so a CI machine with the newest SIMD still tests the fallbacks: on x86-64 with
# T2MX_FORCE_ISA=avx2 and =reference (runtime/kernels/cpu_features.h); on aarch64 under
# `qemu-aarch64 -cpu cortex-a72` (ARMv8.0, no dot product: the real feature detection picks the
# fallback) and with T2MX_FORCE_ISA=reference. Test names get the suffix `@avx2`, `@reference`,
# `@cortex_a72`.
# Every suite links t2mx_test_files (tests/support/scratch_files.h).
function(t2mx_add_test name)
  cmake_parse_arguments(ARG "HOST_ONLY;TORCH;WRITES_FILES;ISA_VARIANTS" "" "SOURCES;LIBS" ${ARGN})
  if((ARG_HOST_ONLY AND T2MX_RUNTIME_ONLY) OR (ARG_TORCH AND NOT T2MX_WITH_TORCH))
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} t2mx_test_files GTest::gtest
                                        GTest::gtest_main)
  t2mx_warnings(${name})
  set(environment "T2MX_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  set(labels "")
  if(ARG_WRITES_FILES)
    list(APPEND labels writes_files)
  endif()
  _t2mx_discover_tests(${name} "" "${environment}" "${labels}")
  if(ARG_ISA_VARIANTS)
    if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
      set(variants cortex_a72 T2MX_QEMU_CPU=cortex-a72 reference T2MX_FORCE_ISA=reference)
    else()
      set(variants avx2 T2MX_FORCE_ISA=avx2 reference T2MX_FORCE_ISA=reference)
    endif()
    list(LENGTH variants n)
    math(EXPR last "${n} - 1")
    foreach(i RANGE 0 ${last} 2)
      math(EXPR j "${i} + 1")
      list(GET variants ${i} variant)
      list(GET variants ${j} setting)
      _t2mx_discover_tests(${name} "${variant}" "${environment};${setting}"
                           "${labels};isa_variant")
    endforeach()
  endif()
endfunction()

# Discovers the gtest cases of `target` (suffix "@variant" unless `variant` is empty) and gives
# them the ENVIRONMENT and LABELS lists. gtest_discover_tests flattens list-valued PROPERTIES
# (two variables become a variable and a stray word), so the properties are set by a small
# script that ctest includes after the discovered list.
function(_t2mx_discover_tests target variant environment labels)
  set(suffix "")
  set(list_var ${target}_TESTS)
  if(NOT variant STREQUAL "")
    set(suffix "@${variant}")
    set(list_var ${target}_${variant}_TESTS)
  endif()
  # PRE_TEST: discovery runs at ctest time, not at build time (cheap under QEMU builds).
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       TEST_SUFFIX "${suffix}" TEST_LIST ${list_var})
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${list_var}_properties.cmake")
  file(WRITE "${script}"
       "if(${list_var})\n"
       "  set_tests_properties(\${${list_var}} PROPERTIES ENVIRONMENT \"${environment}\"\n"
       "                       LABELS \"${labels}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()

# t2mx_add_benchmark(NAME SOURCES ... LIBS ...): host only, never run by ctest.
function(t2mx_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT T2MX_BUILD_BENCHMARKS OR CMAKE_CROSSCOMPILING)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  t2mx_warnings(${name})
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/support/CMakeLists.txt)
  add_subdirectory(support)
endif()

file(GLOB _suites LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _suites)
foreach(suite ${_suites})
  if(NOT suite STREQUAL "support" AND IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${suite}
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
