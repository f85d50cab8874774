# training/train: the training loop of t2mx-train, its checkpoints, batch sampler, progress
# line, CSV log and loss-curve image (tools/plot), the data-parallel process group (c10d Gloo),
# and the stages (one per trained model).
# t2mx_train_support: the torch-free parts (fast to compile, testable without LibTorch).
add_library(t2mx_train_support STATIC
  batch_sampler.cc
  loss_curve_plot.cc
  process_group_options.cc
  training_progress.cc)
target_link_libraries(t2mx_train_support PUBLIC t2mx_core t2mx_platform t2mx_plot)
t2mx_warnings(t2mx_train_support)

# t2mx_train: checkpoints and the loop (LibTorch).
if(NOT T2MX_WITH_TORCH)
  return()
endif()
add_library(t2mx_train STATIC
  checkpoint.cc
  cpu_threads.cc
  process_group.cc
  trainer.cc)
target_link_libraries(t2mx_train PUBLIC t2mx_train_support t2mx_model_config ${TORCH_LIBRARIES}
                                 PRIVATE ${CMAKE_DL_LIBS} ${T2MX_GLOO_LIBRARY})
# c10d's ProcessGroupGloo.hpp (declared under USE_C10D_GLOO, which LibTorch's targets define)
# includes Gloo's headers.
target_include_directories(t2mx_train PRIVATE ${T2MX_GLOO_INCLUDE_DIR})
t2mx_warnings(t2mx_train)
target_precompile_headers(t2mx_train PRIVATE <torch/torch.h>)

# t2mx_train_stages: the stages on packed data and models, and the subcommands' work.
add_library(t2mx_train_stages STATIC
  feature_normalizer.cc
  frozen_expert.cc
  global_batch.cc
  stage_data.cc
  caption_tokens.cc
  vq_stage.cc
  text_stage.cc
  gpt_stage.cc
  stage_runs.cc
  validation_batches.cc)
target_link_libraries(t2mx_train_stages PUBLIC t2mx_train t2mx_models t2mx_data t2mx_text_file)
target_compile_definitions(t2mx_train_stages PRIVATE
  T2MX_CLIP_MERGES="${PROJECT_SOURCE_DIR}/assets/clip/bpe_simple_vocab_16e6.txt.gz")
t2mx_warnings(t2mx_train_stages)
target_precompile_headers(t2mx_train_stages PRIVATE <torch/torch.h>)
