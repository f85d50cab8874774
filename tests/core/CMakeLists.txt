t2mx_add_test(core_test SOURCES status_test.cc sha256_test.cc LIBS t2mx_core)
