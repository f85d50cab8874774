# runtime/motion: the SMPL-X skeleton and the T2M-X motion representation.
add_library(t2mx_motion STATIC
  skeleton.cc
  rotation.cc
  forward_kinematics.cc
  smplx_sequence.cc
  body_feature.cc
  feature_encoder.cc
  motion_assembler.cc
  root_integrator.cc
  humanml3d.cc
  humanml3d_stream.cc
  mirror.cc
  resample.cc
  end_settle.cc
  motion_limits.cc)
target_link_libraries(t2mx_motion PUBLIC t2mx_core Eigen3::Eigen)
t2mx_runtime_library(t2mx_motion)
