# training/eval: the evaluator. t2mx_eval_core is torch-free (Guo et al.'s metrics on Eigen
# matrices, the token loop, label windows and accuracy) so its tests build in seconds. Tokens are
# drawn by the runtime's own sampler (runtime/gpt/token_sampler.h): one rule set for the device
# and the evaluator.
# The quality report (markdown, JSON, read back with nlohmann-json) and the ablation's merged
# report and figure (tools/plot) are here too.
find_package(nlohmann_json 3 REQUIRED)
add_library(t2mx_eval_core STATIC
  metrics.cc
  label_windows.cc
  label_accuracy.cc
  token_sequence.cc
  caption_words.cc
  extractor_kind.cc
  quality_report.cc
  quality_report_reader.cc
  ablation_report.cc)
target_link_libraries(t2mx_eval_core PUBLIC t2mx_data t2mx_gpt t2mx_plot Eigen3::Eigen
  PRIVATE t2mx_export nlohmann_json::nlohmann_json)
t2mx_warnings(t2mx_eval_core)

# t2mx_eval: the LibTorch parts (the label classifier).
if(NOT T2MX_WITH_TORCH)
  return()
endif()
add_library(t2mx_eval STATIC
  label_classifier.cc
  feature_extractor.cc
  generate.cc
  runtime_generation.cc
  eval_run.cc)
target_link_libraries(t2mx_eval PUBLIC t2mx_eval_core t2mx_train_stages t2mx_models t2mx_train
  t2mx_session t2mx_platform ${TORCH_LIBRARIES})
t2mx_warnings(t2mx_eval)
target_precompile_headers(t2mx_eval PRIVATE <torch/torch.h>)
