# Tests of training/eval. eval_core_test is torch-free (metrics, sampler rules, accuracy, the
# quality report read back and merged).
t2mx_add_test(eval_core_test HOST_ONLY
  SOURCES metrics_test.cc token_sequence_test.cc label_accuracy_test.cc caption_words_test.cc
          ablation_report_test.cc
  LIBS t2mx_eval_core)

t2mx_add_test(eval_test HOST_ONLY TORCH WRITES_FILES
  SOURCES label_classifier_test.cc generate_test.cc feature_extractor_test.cc
  LIBS t2mx_eval t2mx_synth t2mx_torch_import t2mx_model_writer)
if(TARGET eval_test)
  target_precompile_headers(eval_test PRIVATE <torch/torch.h>)
endif()
