# Rig tests: the driver against a double-precision SMPL-X reference, the file format and its
# verifier, fp16 conversion, and the shipped stand-in rig.
add_library(t2mx_rig_test_support STATIC random_rig.cc smplx_reference.cc)
target_link_libraries(t2mx_rig_test_support PUBLIC t2mx_rig_builder Eigen3::Eigen)
t2mx_warnings(t2mx_rig_test_support)

t2mx_add_test(rig_test WRITES_FILES
  SOURCES rig_driver_test.cc rig_file_test.cc
  LIBS t2mx_rig_test_support t2mx_test_support)

# The stand-in rig generator and the SMPL-X importer live in the converter (built in every
# configuration).
if(TARGET t2mx_rig_convert)
  t2mx_add_test(rig_convert_test WRITES_FILES
    SOURCES standin_rig_test.cc smplx_import_test.cc
    LIBS t2mx_rig_test_support t2mx_rig_convert)
endif()

t2mx_add_benchmark(rig_benchmark
  SOURCES rig_benchmark.cc
  LIBS t2mx_rig_builder)

# The converter commands end to end: runs the t2mx-convert program, so host builds only.
if(TARGET t2mx-convert AND TARGET t2mx_rig_convert AND NOT CMAKE_CROSSCOMPILING)
  t2mx_add_test(rig_convert_cli_test WRITES_FILES
    SOURCES convert_cli_test.cc
    LIBS t2mx_rig_test_support t2mx_export t2mx_export_test_support)
  add_dependencies(rig_convert_cli_test t2mx-convert)
  target_compile_definitions(rig_convert_cli_test
    PRIVATE T2MX_CONVERT_PROGRAM="$<TARGET_FILE:t2mx-convert>")
endif()
