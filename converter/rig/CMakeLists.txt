# converter/rig: making .t2mxrig files — the license-free stand-in rig generator and the
# SMPL-X model importer (SMPLX_NEUTRAL.npz). No LibTorch: built in every configuration.
add_library(t2mx_rig_convert STATIC
  standin_rig.cc
  smplx_npz_import.cc)
target_link_libraries(t2mx_rig_convert PUBLIC t2mx_rig_builder t2mx_motion t2mx_export)
t2mx_warnings(t2mx_rig_convert)

# The `rig` and `standin-rig` subcommands of t2mx-convert (its main lists them in its table).
if(TARGET t2mx-convert)
  target_sources(t2mx-convert PRIVATE rig_command.cc standin_rig_command.cc)
  target_link_libraries(t2mx-convert PRIVATE t2mx_rig_convert)
endif()
