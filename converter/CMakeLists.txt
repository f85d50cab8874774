# converter: t2mx-convert and the model writer library. The writer and the subcommands here
# need no LibTorch (built in every configuration); LibTorch subcommands are added in their
# own files, listed only when T2MX_WITH_TORCH.
add_subdirectory(model_writer)

add_executable(t2mx-convert
  convert_main.cc
  example_command.cc)
target_link_libraries(t2mx-convert PRIVATE t2mx_cli t2mx_model_writer t2mx_model)
t2mx_warnings(t2mx-convert)
if(T2MX_WITH_TORCH)
  # `model`: trained run folders, read with LibTorch (converter/torch_import).
  add_subdirectory(torch_import)
  # The int8 accuracy report and the activation calibration (runtime on the files; no LibTorch
  # of their own).
  add_library(t2mx_accuracy_report STATIC accuracy_report.cc activation_calibration.cc
                                          dense_layer_paths.cc)
  target_link_libraries(t2mx_accuracy_report PUBLIC t2mx_session t2mx_model t2mx_model_writer
                                             PRIVATE t2mx_synth t2mx_export)
  t2mx_warnings(t2mx_accuracy_report)
  target_sources(t2mx-convert PRIVATE model_command.cc)
  target_link_libraries(t2mx-convert PRIVATE t2mx_torch_import t2mx_accuracy_report t2mx_data)
  target_compile_definitions(t2mx-convert PRIVATE T2MX_HAVE_TORCH=1)
endif()
add_subdirectory(rig)
