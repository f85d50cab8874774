# Model file suite: writer <-> loader round trip, corruption table, truncation and byte flips,
# the inspect report, and the real t2mx-convert / t2mx programs end to end.
t2mx_add_test(model_test WRITES_FILES
  SOURCES model_round_trip_test.cc model_corruption_test.cc inspect_report_test.cc
  LIBS t2mx_model t2mx_model_writer t2mx_model_report t2mx_export_test_support)

if(TARGET t2mx AND TARGET t2mx-convert)
  string(REPLACE ";" "|" _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  add_test(NAME model_cli_example_and_inspect
           COMMAND ${CMAKE_COMMAND} -DCONVERT=$<TARGET_FILE:t2mx-convert> -DT2MX=$<TARGET_FILE:t2mx>
                   "-DEMULATOR=${_emulator}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_example_inspect.cmake)
  set_tests_properties(model_cli_example_and_inspect PROPERTIES LABELS writes_files)
endif()

t2mx_add_benchmark(model_load_benchmark
  SOURCES model_load_benchmark.cc
  LIBS t2mx_model t2mx_model_writer)
