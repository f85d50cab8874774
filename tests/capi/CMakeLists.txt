# C API suite: a C program (compiled as C) against libt2mx. Not GoogleTest (C has none); a
# plain ctest that fails on a non-zero exit, run through the emulator in cross builds.
add_executable(capi_model_test model_capi_test.c capi_fixture.cc)
set_source_files_properties(model_capi_test.c PROPERTIES LANGUAGE C)
set_target_properties(capi_model_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(capi_model_test PRIVATE t2mx_runtime t2mx_model_writer t2mx_test_files)
t2mx_warnings(capi_model_test)
add_test(NAME capi_model_test COMMAND capi_model_test)
set_tests_properties(capi_model_test PROPERTIES LABELS writes_files)
if(TARGET capi_model_test)
  target_compile_definitions(capi_model_test PRIVATE
    T2MX_STANDIN_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
endif()

# The session C API from C++ (GoogleTest): frames, callback, buffers, heap, threads, misuse.
t2mx_add_test(session_capi_test ISA_VARIANTS
  SOURCES session_capi_test.cc
  LIBS t2mx_runtime t2mx_model_writer t2mx_test_support)
if(TARGET session_capi_test)
  target_compile_definitions(session_capi_test PRIVATE
    T2MX_STANDIN_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
endif()
