# converter/rig: making .t2mxrig files — the license-free stand-in rig generator and the
# SMPL-X model importer (SMPLX_NEUTRAL.npz). No LibTorch: built in every configuration.
add_library(t2mx_rig_convert STATIC
  standin_rig.cc)
target_link_libraries(t2mx_rig_convert PUBLIC t2mx_rig_builder t2mx_motion)
t2mx_warnings(t2mx_rig_convert)
