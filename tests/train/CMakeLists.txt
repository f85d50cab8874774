# Tests of training/train: the torch-free support (sampler, loss curves, progress) in one quick
# suite,
# checkpoints and the loop (LibTorch) in another.
t2mx_add_test(train_support_test HOST_ONLY WRITES_FILES
  SOURCES batch_sampler_test.cc loss_curve_plot_test.cc training_progress_test.cc
  LIBS t2mx_train_support)

t2mx_add_test(train_test HOST_ONLY TORCH WRITES_FILES
  SOURCES checkpoint_test.cc trainer_test.cc
  LIBS t2mx_train)
# Its own precompiled header: the library's is built -fPIC, executables are -fPIE (REUSE_FROM
# would be an invalid-pch error).
if(TARGET train_test)
  target_precompile_headers(train_test PRIVATE <torch/torch.h>)
endif()

# End-to-end stage runs on a small synthetic packed dataset, and the t2mx-train command line.
t2mx_add_test(train_stages_test HOST_ONLY WRITES_FILES
  SOURCES vq_stage_test.cc stage_pipeline_test.cc train_commands_test.cc
          ${PROJECT_SOURCE_DIR}/training/cli/train_stage_arguments.cc
          ${PROJECT_SOURCE_DIR}/training/cli/train_vq_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/train_text_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/train_gpt_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/train_all_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/eval_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/eval_report_command.cc
          ${PROJECT_SOURCE_DIR}/training/cli/progress_bar.cc
  LIBS t2mx_train_stages t2mx_synth t2mx_train_arguments t2mx_eval
  TORCH)
if(TARGET train_stages_test)
  target_precompile_headers(train_stages_test PRIVATE <torch/torch.h>)
endif()

# Data-parallel training: t2mx-train processes as ranks on this machine (FileStore rendezvous
# in each test's own folder).
t2mx_add_test(data_parallel_test HOST_ONLY TORCH WRITES_FILES
  SOURCES data_parallel_test.cc
  LIBS t2mx_train_stages t2mx_synth)
if(TARGET data_parallel_test)
  target_precompile_headers(data_parallel_test PRIVATE <torch/torch.h>)
  add_dependencies(data_parallel_test t2mx-train)
  target_compile_definitions(data_parallel_test PRIVATE T2MX_TRAIN_EXE="$<TARGET_FILE:t2mx-train>")
endif()
