# tests/models: the LibTorch models and losses (tiny sizes, seconds), and the torch-free config.
t2mx_add_test(models_config_test SOURCES model_config_test.cc LIBS t2mx_model_config HOST_ONLY)

t2mx_add_test(models_test
  SOURCES vq_vae_test.cc gpt_test.cc consistency_test.cc text_encoder_test.cc
          parameter_names_test.cc
  LIBS t2mx_models
  HOST_ONLY)
if(TARGET models_test)
  # Own header precompiled: executables build with -fPIE, the library with -fPIC.
  target_precompile_headers(models_test PRIVATE <torch/torch.h>)
endif()
