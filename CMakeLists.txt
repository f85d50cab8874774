# t2mx: expressive text-to-motion on the device. Top level: options, dependencies, components.
cmake_minimum_required(VERSION 3.22)
project(t2mx VERSION 0.1.0 LANGUAGES C CXX)

option(T2MX_RUNTIME_ONLY "Build only the runtime, its tools and tests (no LibTorch)" OFF)
option(T2MX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(T2MX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(T2MX_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(T2MX_WITH_TORCH "Build the LibTorch parts of training/ (OFF: torch-free host code only)" ON)

if(CMAKE_CROSSCOMPILING AND NOT T2MX_RUNTIME_ONLY)
  message(STATUS "t2mx: cross build, LibTorch parts are off (T2MX_RUNTIME_ONLY=ON)")
  set(T2MX_RUNTIME_ONLY ON CACHE BOOL "" FORCE)
endif()
# Runtime-only builds have no LibTorch either (a normal variable: shadows the cache option
# for this configuration only). Everything below tests T2MX_WITH_TORCH alone.
if(T2MX_RUNTIME_ONLY)
  set(T2MX_WITH_TORCH OFF)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(T2mxWarnings)
include(T2mxDependencies)

if(T2MX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# IEEE arithmetic as written, everywhere: GCC otherwise fuses a * b + c into one rounding where
# the CPU has FMA (always on AArch64), so the same source would give x86-64 and aarch64
# different bits (a model file written on one, a token drawn on the other). Kernels that want
# a fused multiply-add say so (std::fma, intrinsics). Clang contracts by default too, even when
# folding constants (clang-14 built a different synthetic benchmark: tests/synth/golden_hash_test.cc).
add_compile_options(-ffp-contract=off)

# force_align: 64 in the schemas needs this wherever flatbuffers headers are used.
add_compile_definitions(FLATBUFFERS_MAX_ALIGNMENT=64)

# Every component includes by path from the repository root ("runtime/model/model.h"),
# and generated headers from the build root ("schemas/t2mx_model_generated.h").
include_directories(${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

foreach(component schemas runtime platform converter tools)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
# Host-only: data, models, training (the LibTorch targets only with T2MX_WITH_TORCH).
if(NOT T2MX_RUNTIME_ONLY AND EXISTS ${PROJECT_SOURCE_DIR}/training/CMakeLists.txt)
  add_subdirectory(training)
endif()

if(T2MX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
