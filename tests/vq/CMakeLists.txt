# The streaming VQ decoders against the whole-sequence reference decode (every CPU path:
# ISA variants and qemu-aarch64).
t2mx_add_test(vq_test ISA_VARIANTS
  SOURCES streaming_decoder_test.cc
  LIBS t2mx_vq t2mx_model_writer t2mx_test_support)
