# tests/models: the LibTorch models and losses (tiny sizes, seconds), and the torch-free config.
t2mx_add_test(models_config_test SOURCES model_config_test.cc LIBS t2mx_model_config HOST_ONLY)

t2mx_add_test(models_test WRITES_FILES
  SOURCES vq_vae_test.cc gpt_test.cc consistency_test.cc text_encoder_test.cc
          parameter_names_test.cc memory_estimate_test.cc row_dropout_test.cc
  LIBS t2mx_models
  HOST_ONLY TORCH)
if(TARGET models_test)
  # Own header precompiled: executables build with -fPIE, the library with -fPIC.
  target_precompile_headers(models_test PRIVATE <torch/torch.h>)
endif()

# Forward+backward step time of the small and paper configurations (not run by ctest).
if(T2MX_WITH_TORCH)
  # One translation unit: no precompiled header (gtest's flags differ from this one's).
  t2mx_add_benchmark(models_step_benchmark SOURCES models_step_benchmark.cc
                     LIBS t2mx_models t2mx_train)
endif()
