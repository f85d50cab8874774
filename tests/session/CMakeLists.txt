# The streaming session (runtime/session) on the tiny example model: frames equal the offline
# decode, continuation, heap, threads, bad use (every CPU path: ISA variants and qemu-aarch64).
t2mx_add_test(session_test ISA_VARIANTS
  SOURCES motion_session_test.cc
  LIBS t2mx_session t2mx_rig t2mx_model_writer t2mx_test_support)
if(TARGET session_test)
  target_compile_definitions(session_test PRIVATE
    T2MX_STANDIN_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
endif()

# The seam of continue_with() on a trained model (T2MX_SEAM_MODEL): prints, never asserts.
t2mx_add_benchmark(seam_benchmark
  SOURCES seam_benchmark.cc
  LIBS t2mx_session t2mx_rig)
if(TARGET seam_benchmark)
  target_compile_definitions(seam_benchmark PRIVATE
    T2MX_STANDIN_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
endif()
