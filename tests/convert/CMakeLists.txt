# The converter's `model` command on runs the tests train (tiny config, a few steps) and on
# T2M-GPT checkpoints written by python3-torch; it runs t2mx-convert and t2mx-train as a user.
if(NOT TARGET t2mx_torch_import)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)  # the report's JSON read back by a real parser
t2mx_add_test(convert_test HOST_ONLY TORCH WRITES_FILES
  SOURCES convert_test.cc accuracy_report_test.cc calibration_test.cc
  LIBS t2mx_torch_import t2mx_accuracy_report t2mx_train_stages t2mx_synth
       t2mx_export_test_support nlohmann_json::nlohmann_json)
if(TARGET convert_test)
  target_precompile_headers(convert_test PRIVATE <torch/torch.h>)
  add_dependencies(convert_test t2mx-convert t2mx-train)
  target_compile_definitions(convert_test PRIVATE
    T2MX_CONVERT_PROGRAM="$<TARGET_FILE:t2mx-convert>"
    T2MX_TRAIN_EXE="$<TARGET_FILE:t2mx-train>"
    T2MX_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
