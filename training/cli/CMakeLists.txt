# training/cli: the t2mx-train executable (a table of subcommands, one file each). LibTorch.
# Its argument reader is a torch-free library of its own, tested (and fuzzed) without LibTorch.
add_library(t2mx_train_arguments STATIC arguments.cc)
target_link_libraries(t2mx_train_arguments PUBLIC t2mx_core)
t2mx_warnings(t2mx_train_arguments)

if(NOT T2MX_WITH_TORCH)
  return()
endif()
add_executable(t2mx-train
  train_main.cc
  data_command.cc
  data_import_command.cc
  data_stats_command.cc
  data_jitter_command.cc
  data_synth_command.cc
  data_export_command.cc
  progress_bar.cc
  canonical_skeleton.cc
  train_stage_arguments.cc
  train_vq_command.cc
  train_text_command.cc
  train_gpt_command.cc
  train_all_command.cc
  eval_command.cc
  eval_report_command.cc
  import_t2mgpt_command.cc)
target_link_libraries(t2mx-train PRIVATE t2mx_data t2mx_rig t2mx_cli t2mx_train_stages t2mx_synth
                                         t2mx_export_rig t2mx_motion_preview t2mx_train_arguments)
target_link_libraries(t2mx-train PRIVATE t2mx_import_t2mgpt)  # import-t2mgpt
target_compile_definitions(t2mx-train PRIVATE
  T2MX_DEFAULT_RIG="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
target_link_libraries(t2mx-train PRIVATE t2mx_eval)  # eval
t2mx_warnings(t2mx-train)
