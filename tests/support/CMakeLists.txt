# tests/support: helpers shared by every test suite.
#   t2mx_test_support: AllocationCounter / EXPECT_NO_HEAP_ALLOCATION (allocation_counter.h).
#   t2mx_test_files: per-process scratch paths (scratch_files.h) and FIFO inputs with a deadline
#   (fifo_input.h); every suite links it. Kept apart so that linking it can never pull the
#   malloc interposer into a binary.
add_library(t2mx_test_files STATIC scratch_files.cc fifo_input.cc)
target_link_libraries(t2mx_test_files PUBLIC GTest::gtest t2mx_core Threads::Threads)
t2mx_warnings(t2mx_test_files)

add_library(t2mx_test_support STATIC
  allocation_counter.cc
  heap_interposer_glibc.cc
  heap_hooks_sanitizer.cc)
target_link_libraries(t2mx_test_support PUBLIC GTest::gtest)
t2mx_warnings(t2mx_test_support)

# The counter's own proof: it sees new/malloc/strdup on its thread and nothing else.
t2mx_add_test(test_support_test SOURCES allocation_counter_test.cc LIBS t2mx_test_support)
