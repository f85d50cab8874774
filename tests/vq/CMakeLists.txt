# The streaming VQ decoders against the whole-sequence reference decode (every CPU path:
# ISA variants and qemu-aarch64).
t2mx_add_test(vq_test ISA_VARIANTS
  SOURCES streaming_decoder_test.cc
  LIBS t2mx_vq t2mx_model_writer t2mx_test_support)

# t2mx's int8 decoders against the XNNPACK backend on the bundled model: prints, never asserts.
t2mx_add_benchmark(decoder_benchmark
  SOURCES decoder_benchmark.cc
  LIBS t2mx_vq t2mx_model)
if(TARGET decoder_benchmark)
  target_compile_definitions(decoder_benchmark PRIVATE
    T2MX_BUNDLED_MODEL="${PROJECT_SOURCE_DIR}/assets/models/t2mx-small.t2mx")
endif()
