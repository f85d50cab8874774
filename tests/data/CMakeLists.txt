# Training data tests: readers on real-format fixtures, preprocessing, the packed dataset and
# `t2mx-train data` end to end. Host only (training/ is not built in runtime-only builds).
if(NOT TARGET t2mx_data)
  return()
endif()
add_library(t2mx_data_fixtures STATIC data_fixtures.cc)
target_link_libraries(t2mx_data_fixtures PUBLIC t2mx_data t2mx_motion_fixtures t2mx_export
                                                t2mx_test_files)
t2mx_warnings(t2mx_data_fixtures)

t2mx_add_test(data_test WRITES_FILES
  SOURCES readers_test.cc preprocess_test.cc packed_test.cc numpy_fixtures_test.cc
  LIBS t2mx_data_fixtures t2mx_data t2mx_export_rig t2mx_export_test_support
  HOST_ONLY)

if(NOT T2MX_RUNTIME_ONLY AND T2MX_WITH_TORCH)
  find_package(nlohmann_json 3 REQUIRED)  # the --json output read back by a real parser
  t2mx_add_test(data_cli_test WRITES_FILES
    SOURCES cli_test.cc
    LIBS t2mx_data_fixtures t2mx_data nlohmann_json::nlohmann_json
    HOST_ONLY TORCH)
endif()
if(TARGET data_cli_test)
  add_dependencies(data_cli_test t2mx-train)
  target_compile_definitions(data_cli_test PRIVATE T2MX_TRAIN_EXE="$<TARGET_FILE:t2mx-train>")
endif()

# `data export` in-process (torch-free: runs under the sanitizers too).
t2mx_add_test(data_export_test WRITES_FILES
  SOURCES data_export_test.cc
          ${PROJECT_SOURCE_DIR}/training/cli/data_export_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/canonical_skeleton.cc
  LIBS t2mx_train_arguments t2mx_synth t2mx_data t2mx_export_rig t2mx_motion_preview t2mx_rig
  HOST_ONLY)
if(TARGET data_export_test)
  target_compile_definitions(data_export_test PRIVATE
    T2MX_DEFAULT_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
endif()
