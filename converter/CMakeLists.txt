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
  target_sources(t2mx-convert PRIVATE model_command.cc)
  target_link_libraries(t2mx-convert PRIVATE t2mx_torch_import)
  target_compile_definitions(t2mx-convert PRIVATE T2MX_HAVE_TORCH=1)
endif()
add_subdirectory(rig)
