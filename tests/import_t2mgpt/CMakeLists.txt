# import-t2mgpt tests: T2M-GPT-format files written by Debian's python3-torch
# (make_t2mgpt_fixtures.py, run by the test itself) read back without Python. Host only.
# torch_pickle_test: the torch-free pickle reader alone, in every host build.
if(TARGET t2mx_torch_save_format)
  t2mx_add_test(torch_pickle_test
    SOURCES torch_pickle_test.cc
    LIBS t2mx_torch_save_format
    HOST_ONLY)
endif()
if(NOT TARGET t2mx_import_t2mgpt)
  return()
endif()
t2mx_add_test(import_t2mgpt_test WRITES_FILES
  SOURCES import_t2mgpt_test.cc train_executable.cc
  LIBS t2mx_import_t2mgpt
  HOST_ONLY TORCH)
if(TARGET import_t2mgpt_test)
  # (No REUSE_FROM of the library's precompiled header: it is built -fPIC, the test -fPIE.)
  set_source_files_properties(train_executable.cc PROPERTIES
    COMPILE_DEFINITIONS "T2MX_TRAIN_EXE=\"$<TARGET_FILE:t2mx-train>\"")
  if(TARGET t2mx-train)
    add_dependencies(import_t2mgpt_test t2mx-train)
  endif()
endif()
