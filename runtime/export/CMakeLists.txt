# runtime/export: file formats for motion and rigs (npy/npz, BVH, glTF binary, SMPL-X
# motion files). Loader/host-tool code: it allocates, never on a per-frame path.
add_library(t2mx_export STATIC
  bvh_reader.cc
  bvh_writer.cc
  export_inputs.cc
  gltf_writer.cc
  npy.cc
  npz.cc
  smplx_motion_files.cc)
target_link_libraries(t2mx_export PUBLIC t2mx_core t2mx_platform t2mx_motion PRIVATE ZLIB::ZLIB)
t2mx_runtime_library(t2mx_export)
