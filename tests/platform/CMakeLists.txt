t2mx_add_test(platform_test WRITES_FILES
  SOURCES atomic_file_test.cc file_mapping_test.cc clock_log_test.cc thread_pool_test.cc
  LIBS t2mx_platform)
