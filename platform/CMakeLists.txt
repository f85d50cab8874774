# platform: the only code that talks to the OS (files, clock, log sink, threads).
add_library(t2mx_platform STATIC
  atomic_file.cc
  clock.cc
  file_digest.cc
  file_mapping.cc
  log.cc
  memory_info.cc
  regular_file.cc
  thread_pool.cc)
target_link_libraries(t2mx_platform PUBLIC t2mx_core t2mx::xnnpack Threads::Threads)
t2mx_runtime_library(t2mx_platform)
