# runtime/model: loads a .t2mx file zero-copy (through platform::MappedFile), verifies it
# (flatbuffers Verifier + semantic check of every schema invariant), and gives typed views.
add_library(t2mx_model STATIC
  model.cc
  model_version.cc
  tensor_view.cc
  tensor_walk.cc
  verify_gpt.cc
  verify_layers.cc
  verify_modality.cc
  verify_model.cc
  verify_text_encoder.cc)
target_link_libraries(t2mx_model PUBLIC t2mx_core t2mx_platform t2mx_schema_t2mx_model)
target_compile_definitions(t2mx_model PRIVATE T2MX_VERSION_STRING="${PROJECT_VERSION}")
t2mx_runtime_library(t2mx_model)
