# t2mx_model_writer: builds .t2mx files from plain C++ structs (FloatModel, the schema's object
# API) and float weights. No LibTorch: used by tests that also run on aarch64 under QEMU.
add_library(t2mx_model_writer STATIC
  example_model.cc
  model_file_builder.cc
  model_serializer.cc
  tensor_builders.cc)
target_link_libraries(t2mx_model_writer PUBLIC t2mx_core t2mx_platform t2mx_kernels t2mx_model
                                               t2mx_motion t2mx_text t2mx_text_file
                                               t2mx_schema_t2mx_model)
target_compile_definitions(t2mx_model_writer PRIVATE
  T2MX_CLIP_MERGES="${PROJECT_SOURCE_DIR}/assets/clip/bpe_simple_vocab_16e6.txt.gz")
t2mx_warnings(t2mx_model_writer)
