# training/models: the T2M-X models in LibTorch (VQ-VAE experts, CLIP-style text encoder,
# multi-indexing GPT, consistency extractors) and their losses.
# t2mx_model_config: the torch-free config structs, their key=value text form and the VQ
# look-ahead computation (cheap to include anywhere).
add_library(t2mx_model_config STATIC model_config.cc memory_estimate.cc vq_lookahead.cc)
target_link_libraries(t2mx_model_config PUBLIC t2mx_core)
t2mx_warnings(t2mx_model_config)

if(NOT T2MX_WITH_TORCH)
  return()
endif()
add_library(t2mx_models STATIC
  vq_vae.cc
  text_encoder.cc
  gpt.cc
  row_dropout.cc
  consistency.cc)
target_link_libraries(t2mx_models PUBLIC t2mx_model_config t2mx_text ${TORCH_LIBRARIES})
t2mx_warnings(t2mx_models)
target_precompile_headers(t2mx_models PRIVATE <torch/torch.h>)
