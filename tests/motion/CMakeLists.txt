# Motion representation tests and the motion benchmark.
add_library(t2mx_motion_fixtures STATIC motion_fixtures.cc)
target_link_libraries(t2mx_motion_fixtures PUBLIC t2mx_motion)
t2mx_warnings(t2mx_motion_fixtures)

t2mx_add_test(motion_test
  SOURCES rotation_test.cc forward_kinematics_test.cc smplx_sequence_test.cc
          feature_round_trip_test.cc humanml3d_test.cc mirror_test.cc
  LIBS t2mx_motion_fixtures t2mx_motion)

# The per-frame paths under t2mx_test_support's allocation counter.
t2mx_add_test(motion_no_heap_test
  SOURCES no_heap_test.cc
  LIBS t2mx_motion_fixtures t2mx_motion t2mx_test_support)

t2mx_add_benchmark(motion_benchmark
  SOURCES motion_benchmark.cc
  LIBS t2mx_motion_fixtures t2mx_motion)
