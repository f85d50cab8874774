# runtime/rig: the SMPL-X rig driver (load + verify a .t2mxrig, forward pass, skinning) and,
# separately, the host-side writer of .t2mxrig files (converter, tests, benchmarks).
add_library(t2mx_rig STATIC
  rig.cc
  rig_invariants.cc
  rig_driver.cc
  shaped_joints.cc
  skinning_kernels.cc)
target_link_libraries(t2mx_rig PUBLIC t2mx_core t2mx_platform t2mx_kernels t2mx_motion
                                      t2mx_schema_t2mx_rig)
t2mx_runtime_library(t2mx_rig)

add_library(t2mx_rig_builder STATIC
  rig_builder.cc
  smplx_layout.cc)
target_link_libraries(t2mx_rig_builder PUBLIC t2mx_rig)
t2mx_warnings(t2mx_rig_builder)
