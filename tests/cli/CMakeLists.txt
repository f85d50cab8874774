# Host-tool command-line pieces that need no LibTorch: t2mx-train's argument reader (numbers
# that overflow or are not finite) and the JSON writer behind every --json output, checked by
# a real JSON parser (nlohmann-json, a test-only dependency). Host only.
if(T2MX_RUNTIME_ONLY OR NOT TARGET t2mx_train_arguments)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
t2mx_add_test(cli_test
  SOURCES arguments_test.cc json_text_test.cc
  LIBS t2mx_train_arguments t2mx_export nlohmann_json::nlohmann_json
  HOST_ONLY)
