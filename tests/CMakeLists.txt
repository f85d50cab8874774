# Test suites: one GoogleTest executable per component folder (tests/<component>/), and
# benchmarks under tests/benchmarks/. Runtime suites are built in every configuration,
# including aarch64 (run through qemu-aarch64, the crosscompiling emulator); host-tool suites
# only when T2MX_RUNTIME_ONLY is off, and suites that need LibTorch only with T2MX_WITH_TORCH.
include(GoogleTest)

# t2mx_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [HOST_ONLY] [TORCH])
# HOST_ONLY: the suite tests host tools (converter, training) and is skipped in runtime-only builds.
# TORCH: the suite needs LibTorch (links it, or runs t2mx-train); skipped without T2MX_WITH_TORCH
# (which runtime-only builds imply).
function(t2mx_add_test name)
  cmake_parse_arguments(ARG "HOST_ONLY;TORCH" "" "SOURCES;LIBS" ${ARGN})
  if((ARG_HOST_ONLY AND T2MX_RUNTIME_ONLY) OR (ARG_TORCH AND NOT T2MX_WITH_TORCH))
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  t2mx_warnings(${name})
  # PRE_TEST: discovery runs at ctest time, not at build time (cheap under QEMU builds).
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES ENVIRONMENT "T2MX_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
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
