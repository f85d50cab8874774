# tests/export: file formats (zip, npy/npz, BVH, glTF binary, SMPL-X motion files).
add_library(t2mx_export_test_support STATIC fixtures.cc gltf_validator.cc host_programs.cc
                                             zip_writer.cc)
target_link_libraries(t2mx_export_test_support PUBLIC t2mx_export t2mx_motion t2mx_test_files
                                                      GTest::gtest ZLIB::ZLIB)
t2mx_warnings(t2mx_export_test_support)
target_compile_definitions(t2mx_export_test_support PRIVATE
  T2MX_EXPORT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

t2mx_add_test(export_test WRITES_FILES
  SOURCES bvh_test.cc gltf_test.cc npz_test.cc smplx_motion_files_test.cc zip_archive_test.cc
  LIBS t2mx_export t2mx_motion t2mx_export_test_support t2mx_test_support ZLIB::ZLIB)

# The rig adapters and `t2mx export`, run in-process (also under QEMU).
if(TARGET t2mx_export_command)
  t2mx_add_test(export_rig_test WRITES_FILES
    SOURCES motion_export_test.cc test_rig.cc
    LIBS t2mx_export_command t2mx_export_rig t2mx_rig_builder t2mx_export_test_support)
endif()

# `t2mx generate` on the bundled model, in-process (also under QEMU).
if(TARGET t2mx_generate_command)
  t2mx_add_test(generate_command_test WRITES_FILES
    SOURCES generate_command_test.cc
    LIBS t2mx_generate_command t2mx_export_test_support)
endif()

t2mx_add_benchmark(export_benchmark
  SOURCES export_benchmark.cc
  LIBS t2mx_export t2mx_export_test_support)

# libzip against our zip reader on the same archives (runtime/export/README.md), when
# Debian's libzip-dev is there. A measuring program, never run by ctest.
# (Debian's libzip CMake config needs the libzip-tools programs: the library is found by hand.)
find_path(LIBZIP_INCLUDE_DIR zip.h)
find_library(LIBZIP_LIBRARY zip)
if(LIBZIP_INCLUDE_DIR AND LIBZIP_LIBRARY)
  t2mx_add_benchmark(zip_reader_comparison
    SOURCES zip_reader_comparison.cc
    LIBS t2mx_export t2mx_export_test_support ${LIBZIP_LIBRARY})
  if(TARGET zip_reader_comparison)
    target_include_directories(zip_reader_comparison PRIVATE ${LIBZIP_INCLUDE_DIR})
  endif()
endif()
