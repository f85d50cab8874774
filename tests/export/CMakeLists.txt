# tests/export: file formats (npy/npz, BVH, glTF binary, SMPL-X motion files).
add_library(t2mx_export_test_support STATIC fixtures.cc host_programs.cc)
target_link_libraries(t2mx_export_test_support PUBLIC t2mx_export t2mx_motion GTest::gtest)
t2mx_warnings(t2mx_export_test_support)

t2mx_add_test(export_test
  SOURCES bvh_test.cc gltf_test.cc npz_test.cc smplx_motion_files_test.cc
  LIBS t2mx_export t2mx_motion t2mx_export_test_support ZLIB::ZLIB)
target_compile_definitions(export_test PRIVATE T2MX_EXPORT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
