# Finds every third-party part. XNNPACK and pthreadpool ship no CMake config in Debian:
# imported targets are made by hand. In the aarch64 build they come from the project's
# sysroot (scripts/install-deps.sh unpacks them there; toolchains/aarch64-linux-gnu.cmake
# points CMAKE_FIND_ROOT_PATH at it).
find_package(Threads REQUIRED)
find_package(FlatBuffers CONFIG REQUIRED)
# flatc always runs on the build machine, also when cross-compiling.
find_program(T2MX_FLATC flatc NO_CMAKE_FIND_ROOT_PATH REQUIRED)

find_path(XNNPACK_INCLUDE_DIR xnnpack.h REQUIRED)
find_library(XNNPACK_LIBRARY XNNPACK REQUIRED)
find_library(PTHREADPOOL_LIBRARY pthreadpool REQUIRED)
find_path(PTHREADPOOL_INCLUDE_DIR pthreadpool.h REQUIRED)
add_library(t2mx::xnnpack INTERFACE IMPORTED)
set_target_properties(t2mx::xnnpack PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${XNNPACK_INCLUDE_DIR};${PTHREADPOOL_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "${XNNPACK_LIBRARY};${PTHREADPOOL_LIBRARY};Threads::Threads")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

find_path(UTF8PROC_INCLUDE_DIR utf8proc.h)
find_library(UTF8PROC_LIBRARY utf8proc)
if(UTF8PROC_INCLUDE_DIR AND UTF8PROC_LIBRARY)
  add_library(t2mx::utf8proc INTERFACE IMPORTED)
  set_target_properties(t2mx::utf8proc PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${UTF8PROC_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${UTF8PROC_LIBRARY}")
endif()

find_package(ZLIB)

if(T2MX_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(T2MX_BUILD_BENCHMARKS AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
endif()

if(T2MX_WITH_TORCH)
  find_package(Torch REQUIRED)
  # Data-parallel training uses LibTorch's c10d Gloo group; its header needs Gloo's
  # (Debian's libgloo-dev, whose library LibTorch itself links).
  find_path(T2MX_GLOO_INCLUDE_DIR gloo/config.h)
  find_library(T2MX_GLOO_LIBRARY gloo)
  if(NOT T2MX_GLOO_INCLUDE_DIR OR NOT T2MX_GLOO_LIBRARY)
    message(FATAL_ERROR "t2mx: Gloo headers not found (apt install libgloo-dev, or run "
                        "scripts/install-deps.sh)")
  endif()
endif()
