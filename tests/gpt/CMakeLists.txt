# The device GPT (runtime/gpt): sampler, exact math, sessions on the example models (same bits
# at every thread count, on every CPU path: ISA variants and qemu-aarch64), heap, arena, bad
# input; and (LibTorch) the equivalence with the trained model it was converted from.
t2mx_add_test(gpt_test ISA_VARIANTS
  SOURCES token_sampler_test.cc exact_math_test.cc gpt_session_test.cc
  LIBS t2mx_gpt t2mx_model_writer t2mx_test_support)

t2mx_add_test(gpt_equivalence_test HOST_ONLY TORCH WRITES_FILES
  SOURCES gpt_equivalence_test.cc
  LIBS t2mx_gpt t2mx_vq t2mx_torch_import t2mx_train_stages t2mx_synth t2mx_export_test_support)
if(TARGET gpt_equivalence_test)
  target_precompile_headers(gpt_equivalence_test PRIVATE <torch/torch.h>)
  add_dependencies(gpt_equivalence_test t2mx-train)
  target_compile_definitions(gpt_equivalence_test PRIVATE
    T2MX_TRAIN_EXE="$<TARGET_FILE:t2mx-train>"
    T2MX_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    T2MX_CLIP_MERGES_FOR_TEST="${PROJECT_SOURCE_DIR}/assets/clip/bpe_simple_vocab_16e6.txt.gz")
endif()

# t2mx_read_bandwidth is made by tests/kernels (x86-64 benchmark builds), added after this folder.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  t2mx_add_benchmark(gpt_benchmark SOURCES gpt_benchmark.cc
                     LIBS t2mx_gpt t2mx_model_writer t2mx_read_bandwidth)
endif()
