# runtime/export: file formats for motion and rigs (npy/npz, BVH, glTF binary, SMPL-X
# motion files). Loader/host-tool code: it allocates, never on a per-frame path.
# The zip reader (central directory, zip64, stored and deflate members, CRC-32) under the
# .npz reader and training/import_t2mgpt's torch.save reader; only core and zlib.
add_library(t2mx_zip_archive STATIC zip_archive.cc)
target_link_libraries(t2mx_zip_archive PUBLIC t2mx_core PRIVATE ZLIB::ZLIB)
t2mx_runtime_library(t2mx_zip_archive)

add_library(t2mx_export STATIC
  bvh_reader.cc
  bvh_writer.cc
  export_inputs.cc
  gltf_writer.cc
  json_text.cc
  npy.cc
  npz.cc
  smplx_motion_files.cc)
target_link_libraries(t2mx_export PUBLIC t2mx_core t2mx_platform t2mx_motion t2mx_zip_archive
  PRIVATE ZLIB::ZLIB)
t2mx_runtime_library(t2mx_export)

# Adapters from the rig and SMPL-X sequence to the exporters (t2mx export, tests).
if(TARGET t2mx_rig)
  add_library(t2mx_export_rig STATIC motion_export.cc)
  target_link_libraries(t2mx_export_rig PUBLIC t2mx_export t2mx_rig t2mx_motion)
  t2mx_runtime_library(t2mx_export_rig)
endif()
